<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="tsmcspo" instantiationToken="{6ac7e5dc-6fb8-5426-6c46-a8385fa1393e}" description="TSMCSPO trajectory-tracking controller for a hydraulic servo (Wang et al. 2019), with SMC, SMCSPO and TSMC" author="tsmcspo-fmu developers" version="0.1.0" generationTool="tsmcspo-fmu fmi3 layer" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="tsmcspo" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="V.s2/rad">
      <BaseUnit kg="1" m="2" s="-1" A="-1" rad="-1"/>
    </Unit>
    <Unit name="V.s/rad">
      <BaseUnit kg="1" m="2" s="-2" A="-1" rad="-1"/>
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
    <Float64 name="theta" valueReference="0" description="measured link angle θ1 (encoder)" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="omega" valueReference="1" description="measured link velocity (SMC and TSMC only)" causality="input" variability="continuous" unit="rad/s" start="0"/>
    <Float64 name="theta_ref" valueReference="2" description="desired angle θ1d" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="omega_ref" valueReference="3" description="desired velocity" causality="input" variability="continuous" unit="rad/s" start="0"/>
    <Float64 name="alpha_ref" valueReference="4" description="desired acceleration" causality="input" variability="continuous" unit="rad/s2" start="0"/>
    <Float64 name="u" valueReference="10" description="servo-valve command, limited to ±u_max" causality="output" variability="discrete" initial="calculated" unit="V"/>
    <Float64 name="theta_d" valueReference="11" description="reference angle used at the last sample" causality="output" variability="discrete" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="omega_d" valueReference="12" description="reference velocity used at the last sample" causality="output" variability="discrete" initial="calculated" unit="rad/s"/>
    <Float64 name="alpha_d" valueReference="13" description="reference acceleration used at the last sample" causality="output" variability="discrete" initial="calculated" unit="rad/s2"/>
    <Float64 name="theta_hat" valueReference="14" description="SPO estimate x̂1" causality="output" variability="discrete" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="omega_hat" valueReference="15" description="SPO estimate x̂2" causality="output" variability="discrete" initial="calculated" unit="rad/s"/>
    <Float64 name="psi_hat" valueReference="16" description="SPO perturbation estimate Ψ̂ (eq. A2)" causality="output" variability="discrete" initial="calculated" unit="rad/s2"/>
    <Float64 name="s_hat" valueReference="17" description="sliding variable of the active law (ŝ for SMCSPO/TSMCSPO, s for SMC/TSMC)" causality="output" variability="discrete" initial="calculated" unit="rad/s"/>
    <Float64 name="e" valueReference="18" description="measured tracking error θ − θd at the last sample" causality="output" variability="discrete" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="u_bar" valueReference="19" description="normalized SPO input ū = (u − D1·x̂2)/(J1·α3) applied over the sample period (eq. 34)" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="controller" valueReference="100" description="control law: 1 SMC, 2 SMCSPO, 3 TSMC, 4 TSMCSPO" causality="parameter" variability="fixed" initial="exact" min="1" max="4" start="4"/>
    <Int32 name="reference" valueReference="101" description="reference source: 0 inputs, 1 figure6" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0"/>
    <Float64 name="Ts" valueReference="102" description="controller sample period (Remark 3)" causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-6" max="1" start="2e-3"/>
    <Float64 name="J1" valueReference="103" description="identified inertia of eq. 32" causality="parameter" variability="tunable" initial="exact" unit="V.s2/rad" min="1e-3" max="1e3" start="3.47"/>
    <Float64 name="D1" valueReference="104" description="identified damping of eq. 32" causality="parameter" variability="tunable" initial="exact" unit="V.s/rad" min="0" max="1e4" start="45.35"/>
    <Float64 name="lambda_d" valueReference="105" description="SPO design pole λd (eq. 15, Table 1)" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0.01" max="1e6" start="10"/>
    <Float64 name="u_max" valueReference="106" description="command limit; the default never binds: the paper&apos;s simulation needs at most 29 V (TSMCSPO)" causality="parameter" variability="tunable" initial="exact" unit="V" min="1e-3" max="1e4" start="1e3"/>
    <Float64 name="beta" valueReference="107" description="β of the terminal surface s = ė + β|e|^r sign(e) (eq. 19, Table 1) [rad^(1-r)/s]" causality="parameter" variability="tunable" initial="exact" min="1e-3" max="1e3" start="10"/>
    <Float64 name="eta" valueReference="108" description="η1 of the terminal reaching term η|ŝ|^r sign(ŝ) of TSMCSPO (eq. 21, 34, Table 1)" causality="parameter" variability="tunable" initial="exact" min="0" max="1e3" start="10"/>
    <Float64 name="r" valueReference="109" description="fractional power r of TSMC and TSMCSPO, 0 &lt; r &lt; 1 (Table 1)" causality="parameter" variability="tunable" initial="exact" min="0.01" max="1" start="0.7"/>
    <Float64 name="delta" valueReference="110" description="Δ of the singularity rule (eq. 22): |e| &lt; Δ counts as e = 0 (Table 1)" causality="parameter" variability="tunable" initial="exact" unit="rad" min="1e-9" max="1" start="0.01"/>
    <Float64 name="eps_c" valueReference="111" description="εc, boundary layer of sat(s/εc) in SMC, SMCSPO and TSMCSPO with switching = sat (Table 1; 0.2 in the experiment)" causality="parameter" variability="tunable" initial="exact" unit="rad/s" min="1e-6" max="1e3" start="1"/>
    <Float64 name="eps_0" valueReference="112" description="ε0, boundary layer of the SPO&apos;s sat(x̃1/ε0) (eq. 6)" causality="parameter" variability="fixed" initial="exact" unit="rad" min="1e-6" max="1e3" start="1"/>
    <Float64 name="gamma" valueReference="113" description="Γ, assumed bound of the perturbation |Ψ| (Assumption 1); TSMCSPO switching gain Γ·R_max·k1/ε0" causality="parameter" variability="tunable" initial="exact" unit="rad/s2" min="0" max="1e3" start="1"/>
    <Float64 name="K1" valueReference="114" description="K1, reaching gain of SMC and SMCSPO (Section 4)" causality="parameter" variability="tunable" initial="exact" unit="rad/s2" min="0" max="1e4" start="10"/>
    <Float64 name="c" valueReference="115" description="c, slope of the linear surface s = ė + c·e of SMC and SMCSPO (Section 4)" causality="parameter" variability="tunable" initial="exact" unit="1/s" min="1e-3" max="1e3" start="10"/>
    <Float64 name="eta2" valueReference="116" description="η2, switching gain of TSMC (Section 4 (c))" causality="parameter" variability="tunable" initial="exact" unit="rad/s2" min="0" max="1e3" start="0.6"/>
    <Float64 name="eta3" valueReference="117" description="η3, terminal reaching gain of TSMC (Section 4 (c))" causality="parameter" variability="tunable" initial="exact" min="0" max="1e3" start="10"/>
    <Int32 name="switching" valueReference="118" description="switching function of TSMCSPO: 1 sign, 2 sat" causality="parameter" variability="tunable" initial="exact" min="1" max="2" start="1"/>
    <Float64 name="theta_d0" valueReference="119" description="offset added to the built-in Figure 6 reference (reference = 1), e.g. the plant&apos;s start angle" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="-1e3" max="1e3" start="0"/>
    <Int32 name="asymmetry" valueReference="120" description="velocity term of the laws: 0 off, 1 direction" causality="parameter" variability="tunable" initial="exact" min="0" max="1" start="0"/>
    <Float64 name="D1_retract" valueReference="121" description="damping of eq. 32 while retracting (velocity &lt; 0), used when asymmetry = 1; D1 is then the extending one" causality="parameter" variability="tunable" initial="exact" unit="V.s/rad" min="0" max="1e4" start="45.35"/>
    <Float64 name="k1" valueReference="130" description="SPO gain k1 = 3·λd·ε0 (eq. 15: k1/ε0 = 3λd)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="rad/s"/>
    <Float64 name="k2" valueReference="131" description="SPO gain k2 = 3·λd²·ε0 (eq. 15: k2/ε0 = 3λd²)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="rad/s2"/>
    <Float64 name="alpha3" valueReference="132" description="SPO gain α3 = √(λd/3) (eq. 15) [s^-1/2]" causality="calculatedParameter" variability="fixed" initial="calculated"/>
    <Float64 name="R_max" valueReference="133" description="R_max = max over ω of |x̃2/Ψ| (eq. 18), 0.11877 s for λd = 10" causality="calculatedParameter" variability="fixed" initial="calculated" unit="s"/>
    <Float64 name="u_db" valueReference="134" description="dead-band compensation: u is offset by ±u_db outside ±u_db_band (the inverse of an overlapped valve spool&apos;s dead band); 0 turns it off" causality="parameter" variability="tunable" initial="exact" unit="V" min="0" max="1e3" start="0"/>
    <Float64 name="u_db_band" valueReference="135" description="half-width of the band around u = 0 in which the dead-band compensation ramps linearly from 0 to ±(u_db_band + u_db)" causality="parameter" variability="tunable" initial="exact" unit="V" min="1e-6" max="1e3" start="0.05"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies="0 1 2 3 4"/>
    <Output valueReference="11" dependencies="0 1 2 3 4"/>
    <Output valueReference="12" dependencies="0 1 2 3 4"/>
    <Output valueReference="13" dependencies="0 1 2 3 4"/>
    <Output valueReference="14" dependencies="0 1 2 3 4"/>
    <Output valueReference="15" dependencies="0 1 2 3 4"/>
    <Output valueReference="16" dependencies="0 1 2 3 4"/>
    <Output valueReference="17" dependencies="0 1 2 3 4"/>
    <Output valueReference="18" dependencies="0 1 2 3 4"/>
    <Output valueReference="19" dependencies="0 1 2 3 4"/>
    <InitialUnknown valueReference="10" dependencies="0 1 2 3 4 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 134 135"/>
    <InitialUnknown valueReference="11" dependencies="0 1 2 3 4 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 134 135"/>
    <InitialUnknown valueReference="12" dependencies="0 1 2 3 4 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 134 135"/>
    <InitialUnknown valueReference="13" dependencies="0 1 2 3 4 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 134 135"/>
    <InitialUnknown valueReference="14" dependencies="0 1 2 3 4 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 134 135"/>
    <InitialUnknown valueReference="15" dependencies="0 1 2 3 4 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 134 135"/>
    <InitialUnknown valueReference="16" dependencies="0 1 2 3 4 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 134 135"/>
    <InitialUnknown valueReference="17" dependencies="0 1 2 3 4 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 134 135"/>
    <InitialUnknown valueReference="18" dependencies="0 1 2 3 4 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 134 135"/>
    <InitialUnknown valueReference="19" dependencies="0 1 2 3 4 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 134 135"/>
    <InitialUnknown valueReference="130" dependencies="100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 134 135"/>
    <InitialUnknown valueReference="131" dependencies="100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 134 135"/>
    <InitialUnknown valueReference="132" dependencies="100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 134 135"/>
    <InitialUnknown valueReference="133" dependencies="100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 134 135"/>
  </ModelStructure>
</fmiModelDescription>
