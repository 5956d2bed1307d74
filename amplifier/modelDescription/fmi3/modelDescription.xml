<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="valve_amplifier" instantiationToken="{d0b2d76b-7380-3d19-5cff-81b53624a885}" description="Proportional-valve amplifier card: a bipolar command u [V] becomes two solenoid currents i_a (u &gt; 0) and i_b (u &lt; 0) with gain, dead-band jump, saturation, command ramp and dither" author="tsmcspo-fmu developers" version="0.1.0" generationTool="tsmcspo-fmu fmi3 layer" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="valve_amplifier" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
      <DisplayUnit name="mA" factor="1e3"/>
    </Unit>
    <Unit name="A/V">
      <BaseUnit kg="-1" m="-2" s="3" A="2"/>
      <DisplayUnit name="mA/V" factor="1e3"/>
    </Unit>
    <Unit name="V/s">
      <BaseUnit kg="1" m="2" s="-4" A="-1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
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
  <DefaultExperiment startTime="0" stopTime="1" stepSize="2e-3"/>
  <ModelVariables>
    <Float64 name="time" valueReference="2147483647" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="0" description="bipolar command: u &gt; 0 drives coil A, u &lt; 0 coil B" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="i_a" valueReference="10" description="coil A current (u &gt; 0), held over the step" causality="output" variability="continuous" initial="calculated" unit="A" displayUnit="mA"/>
    <Float64 name="i_b" valueReference="11" description="coil B current (u &lt; 0), held over the step" causality="output" variability="continuous" initial="calculated" unit="A" displayUnit="mA"/>
    <Float64 name="i_signed" valueReference="12" description="signed current i_a − i_b: the card&apos;s output stage before the split onto the coils" causality="output" variability="continuous" initial="calculated" unit="A" displayUnit="mA"/>
    <Float64 name="u_ramped" valueReference="13" description="the command after the ramp (slew-rate limit) at the end of the step" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="gain" valueReference="100" description="current per volt of command" causality="parameter" variability="fixed" initial="exact" unit="A/V" displayUnit="mA/V" min="0" max="100" start="0.08"/>
    <Float64 name="u_threshold" valueReference="101" description="dead-band threshold: |u| at or below it gives no current" causality="parameter" variability="fixed" initial="exact" unit="V" min="0" max="1e3" start="0"/>
    <Float64 name="i_jump" valueReference="102" description="dead-band jump: current offset added once |u| exceeds u_threshold (&lt; i_max)" causality="parameter" variability="fixed" initial="exact" unit="A" displayUnit="mA" min="0" max="99" start="0"/>
    <Float64 name="i_max" valueReference="103" description="saturation of each coil current" causality="parameter" variability="fixed" initial="exact" unit="A" displayUnit="mA" min="1e-6" max="100" start="0.8"/>
    <Float64 name="slew_rate" valueReference="104" description="command ramp: largest rate of change of the command; 0 turns the ramp off" causality="parameter" variability="fixed" initial="exact" unit="V/s" min="0" max="1e9" start="0"/>
    <Float64 name="dither_amplitude" valueReference="105" description="dither: amplitude of the sine current added to the signed current (&lt;= i_max); 0 turns it off" causality="parameter" variability="fixed" initial="exact" unit="A" displayUnit="mA" min="0" max="100" start="0"/>
    <Float64 name="dither_frequency" valueReference="106" description="dither frequency; each step carries the dither&apos;s mean over the step" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="1e-3" max="1e6" start="100"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies="0"/>
    <Output valueReference="11" dependencies="0"/>
    <Output valueReference="12" dependencies="0"/>
    <Output valueReference="13" dependencies="0"/>
    <InitialUnknown valueReference="10" dependencies="0 100 101 102 103 104 105 106"/>
    <InitialUnknown valueReference="11" dependencies="0 100 101 102 103 104 105 106"/>
    <InitialUnknown valueReference="12" dependencies="0 100 101 102 103 104 105 106"/>
    <InitialUnknown valueReference="13" dependencies="0 100 101 102 103 104 105 106"/>
  </ModelStructure>
</fmiModelDescription>
