<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="valve_amplifier" guid="{138d9221-bed8-f47b-91f2-3eb7156b581e}" description="Proportional-valve amplifier card: a bipolar command u [V] becomes two solenoid currents i_a (u &gt; 0) and i_b (u &lt; 0) with gain, dead-band jump, saturation, command ramp and dither" author="tsmcspo-fmu developers" version="0.1.0" generationTool="tsmcspo-fmu fmi2 layer" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="valve_amplifier" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi2Discard"/>
    <Category name="logStatusError" description="Messages with status fmi2Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi2Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="2e-3"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="u" valueReference="0" description="bipolar command: u &gt; 0 drives coil A, u &lt; 0 coil B" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="i_a" valueReference="10" description="coil A current (u &gt; 0), held over the step" causality="output" variability="continuous" initial="calculated">
      <Real unit="A" displayUnit="mA"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="i_b" valueReference="11" description="coil B current (u &lt; 0), held over the step" causality="output" variability="continuous" initial="calculated">
      <Real unit="A" displayUnit="mA"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="i_signed" valueReference="12" description="signed current i_a − i_b: the card&apos;s output stage before the split onto the coils" causality="output" variability="continuous" initial="calculated">
      <Real unit="A" displayUnit="mA"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="u_ramped" valueReference="13" description="the command after the ramp (slew-rate limit) at the end of the step" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="gain" valueReference="100" description="current per volt of command" causality="parameter" variability="fixed" initial="exact">
      <Real unit="A/V" displayUnit="mA/V" min="0" max="100" start="0.08"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="u_threshold" valueReference="101" description="dead-band threshold: |u| at or below it gives no current" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0" max="1e3" start="0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="i_jump" valueReference="102" description="dead-band jump: current offset added once |u| exceeds u_threshold (&lt; i_max)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="A" displayUnit="mA" min="0" max="99" start="0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="i_max" valueReference="103" description="saturation of each coil current" causality="parameter" variability="fixed" initial="exact">
      <Real unit="A" displayUnit="mA" min="1e-6" max="100" start="0.8"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="slew_rate" valueReference="104" description="command ramp: largest rate of change of the command; 0 turns the ramp off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/s" min="0" max="1e9" start="0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="dither_amplitude" valueReference="105" description="dither: amplitude of the sine current added to the signed current (&lt;= i_max); 0 turns it off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="A" displayUnit="mA" min="0" max="100" start="0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="dither_frequency" valueReference="106" description="dither frequency; each step carries the dither&apos;s mean over the step" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="1e-3" max="1e6" start="100"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="3" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="4" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="5" dependencies="1" dependenciesKind="dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies="1 6 7 8 9 10 11 12" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="3" dependencies="1 6 7 8 9 10 11 12" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="4" dependencies="1 6 7 8 9 10 11 12" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="5" dependencies="1 6 7 8 9 10 11 12" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
