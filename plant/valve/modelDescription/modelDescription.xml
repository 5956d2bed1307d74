<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="hydraulic_servo_valve" guid="{3c60894a-381e-6907-75a9-da47d1a08533}" description="The critically lapped 4/3 servo valve of hydraulic_servo alone (flow terms of eq. 28): command u and chamber pressures p1, p2 in, flows Q1, Q2 into the chambers out" author="tsmcspo-fmu developers" version="0.1.0" generationTool="tsmcspo-fmu fmi2 layer" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="hydraulic_servo_valve" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi2Discard"/>
    <Category name="logStatusError" description="Messages with status fmi2Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi2Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="40" stepSize="2e-3"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="u" valueReference="0" description="servo-valve command (saturated at ±u_sat)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="p1" valueReference="1" description="cap-side chamber pressure P1 (from the cylinder)" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="MPa" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="p2" valueReference="2" description="rod-side chamber pressure P2 (from the cylinder)" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="MPa" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="Q1" valueReference="10" description="flow into chamber 1 (eq. 28), for the step" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="Q2" valueReference="11" description="flow into chamber 2 (eq. 28), for the step" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="x_v" valueReference="17" description="spool position in volts at the step&apos;s end" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="Ps" valueReference="110" description="supply pressure" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" min="1e5" max="1e9" start="2e7"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="Pt" valueReference="111" description="tank pressure" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" min="0" max="1e8" start="0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="Q_nom" valueReference="120" description="valve nominal flow per metering edge at dp_nom and u_nom (10 l/min)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3/s" displayUnit="l/min" min="1e-9" max="1" start="1.6666666666666666e-4"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="dp_nom" valueReference="121" description="pressure drop per edge of the rating" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" min="1e3" max="1e9" start="3.5e6"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="u_nom" valueReference="122" description="command of the rating" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="1e-3" max="1e3" start="10"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="u_sat" valueReference="123" description="spool saturation: |x_v| ≤ u_sat" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="1e-3" max="1e3" start="10"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="tau_v" valueReference="124" description="spool time constant τv; 0 (and any value below 1e-6 s): the spool follows u at once" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="10" start="0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="dp_reg" valueReference="125" description="regularisation pressure of √|Δp| near Δp = 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" min="1" max="1e8" start="1e5"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="kv" valueReference="202" description="valve flow gain = Q_nom/(u_nom·√dp_nom)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4" dependencies="1 2 3 7 8 9 10 11 12 13 14" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="5" dependencies="1 2 3 7 8 9 10 11 12 13 14" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="6" dependencies="1 2 3 7 8 9 10 11 12 13 14" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="15" dependencies="7 8 9 10 11 12 13 14" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
