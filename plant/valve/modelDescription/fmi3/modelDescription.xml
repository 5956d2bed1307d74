<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="hydraulic_servo_valve" instantiationToken="{c4258c52-051e-03c3-dcf6-9cd895006630}" description="The critically lapped 4/3 servo valve of hydraulic_servo alone (flow terms of eq. 28): command u and chamber pressures p1, p2 in, flows Q1, Q2 into the chambers out" author="tsmcspo-fmu developers" version="0.1.0" generationTool="tsmcspo-fmu fmi3 layer" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="hydraulic_servo_valve" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="1e-5"/>
      <DisplayUnit name="MPa" factor="1e-6"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="l/min" factor="6e4"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Sample instants, mode changes and other events"/>
    <Category name="logStatusWarning" description="Messages with status fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi3Discard"/>
    <Category name="logStatusError" description="Messages with status fmi3Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi3Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="40" stepSize="2e-3"/>
  <ModelVariables>
    <Float64 name="time" valueReference="2147483647" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="0" description="servo-valve command (saturated at ±u_sat)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="p1" valueReference="1" description="cap-side chamber pressure P1 (from the cylinder)" causality="input" variability="continuous" unit="Pa" displayUnit="MPa" start="0"/>
    <Float64 name="p2" valueReference="2" description="rod-side chamber pressure P2 (from the cylinder)" causality="input" variability="continuous" unit="Pa" displayUnit="MPa" start="0"/>
    <Float64 name="Q1" valueReference="10" description="flow into chamber 1 (eq. 28), for the step" causality="output" variability="continuous" initial="calculated" unit="m3/s" displayUnit="l/min"/>
    <Float64 name="Q2" valueReference="11" description="flow into chamber 2 (eq. 28), for the step" causality="output" variability="continuous" initial="calculated" unit="m3/s" displayUnit="l/min"/>
    <Float64 name="x_v" valueReference="17" description="spool position in volts at the step&apos;s end" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="Ps" valueReference="110" description="supply pressure" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="MPa" min="1e5" max="1e9" start="2e7"/>
    <Float64 name="Pt" valueReference="111" description="tank pressure" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="MPa" min="0" max="1e8" start="0"/>
    <Float64 name="Q_nom" valueReference="120" description="valve nominal flow per metering edge at dp_nom and u_nom (10 l/min)" causality="parameter" variability="fixed" initial="exact" unit="m3/s" displayUnit="l/min" min="1e-9" max="1" start="1.6666666666666666e-4"/>
    <Float64 name="dp_nom" valueReference="121" description="pressure drop per edge of the rating" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="MPa" min="1e3" max="1e9" start="3.5e6"/>
    <Float64 name="u_nom" valueReference="122" description="command of the rating" causality="parameter" variability="fixed" initial="exact" unit="V" min="1e-3" max="1e3" start="10"/>
    <Float64 name="u_sat" valueReference="123" description="spool saturation: |x_v| ≤ u_sat" causality="parameter" variability="fixed" initial="exact" unit="V" min="1e-3" max="1e3" start="10"/>
    <Float64 name="tau_v" valueReference="124" description="spool time constant τv; 0 (and any value below 1e-6 s): the spool follows u at once" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="10" start="0"/>
    <Float64 name="dp_reg" valueReference="125" description="regularisation pressure of √|Δp| near Δp = 0" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="MPa" min="1" max="1e8" start="1e5"/>
    <Float64 name="kv" valueReference="202" description="valve flow gain = Q_nom/(u_nom·√dp_nom)" causality="calculatedParameter" variability="fixed" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="17" dependencies=""/>
    <InitialUnknown valueReference="10" dependencies="0 1 2 110 111 120 121 122 123 124 125"/>
    <InitialUnknown valueReference="11" dependencies="0 1 2 110 111 120 121 122 123 124 125"/>
    <InitialUnknown valueReference="17" dependencies="0 1 2 110 111 120 121 122 123 124 125"/>
    <InitialUnknown valueReference="202" dependencies="110 111 120 121 122 123 124 125"/>
  </ModelStructure>
</fmiModelDescription>
