<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="hydraulic_servo" guid="{035cce7e-26e6-49a8-e05e-948c86aa4428}" description="Hydraulic servo of the TSMCSPO paper (Wang et al. 2019): valve-controlled single-rod cylinder driving a link (eq. 25-28, nonlinear) or the identified 2nd-order model (eq. 32, 35)" author="tsmcspo-fmu developers" version="0.1.0" generationTool="tsmcspo-fmu fmi2 layer" variableNamingConvention="flat" numberOfEventIndicators="4">
  <ModelExchange modelIdentifier="hydraulic_servo" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="hydraulic_servo" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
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
    <Unit name="V/rad">
      <BaseUnit kg="1" m="2" s="-3" A="-1" rad="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="1e-5"/>
      <DisplayUnit name="MPa" factor="1e-6"/>
    </Unit>
    <Unit name="m3/(s.Pa)">
      <BaseUnit kg="-1" m="4" s="1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/V">
      <BaseUnit m="-1" s="1" A="1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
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
    <ScalarVariable name="F_ext" valueReference="1" description="external load on the piston, positive against extension (adds to F_d of eq. 27)" causality="input" variability="continuous">
      <Real unit="N" min="-1e6" max="1e6" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="theta" valueReference="10" description="link angle θ1 (eq. 25: x_p = x_p0 + R·θ1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="omega" valueReference="11" description="link angular velocity θ̇1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="theta_meas" valueReference="12" description="encoder reading: theta quantized to encoder_resolution" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="x_p" valueReference="13" description="piston position x_L (0 .. stroke)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="v_p" valueReference="14" description="piston velocity ẋ_L" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="p1" valueReference="15" description="cap-side chamber pressure P1 (eq. 28)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="MPa"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="p2" valueReference="16" description="rod-side chamber pressure P2 (eq. 28)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="MPa"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="x_v" valueReference="17" description="spool position in volts (= saturated u when tau_v = 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="F_hyd" valueReference="18" description="hydraulic force A1·P1 − A2·P2 on the piston" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="F_stop" valueReference="19" description="end-stop force on the piston" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="n_steps" valueReference="20" description="accepted internal integrator steps since initialization" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="n_rejected" valueReference="21" description="rejected internal integrator steps since initialization" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="model" valueReference="100" description="plant model: 1 reduced, 2 nonlinear" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="2"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="theta_start" valueReference="101" description="initial link angle" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="encoder_resolution" valueReference="102" description="encoder quantum (0.018°, Section 5); 0 turns quantization off" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" start="3.1415926535897925e-4"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="d_bore" valueReference="103" description="piston (bore) diameter; A1 = π/4·d_bore²" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-3" max="1" start="0.04"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="d_rod" valueReference="104" description="rod diameter; A2 = π/4·(d_bore² − d_rod²)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="0.99" start="0.02"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="stroke" valueReference="105" description="stroke L: end stops at x_p = 0 and x_p = L" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-3" max="10" start="0.2"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="V01" valueReference="106" description="dead volume of chamber 1 (at x_p = 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" min="1e-9" max="1" start="4e-5"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="V02" valueReference="107" description="dead volume of chamber 2 (at x_p = L)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" min="1e-9" max="1" start="4e-5"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="R" valueReference="108" description="link radius of eq. 25 (x_p = x_p0 + R·θ)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-3" max="10" start="0.2"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="x_p0" valueReference="109" description="piston position at θ = 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="10" start="0.02"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="Ps" valueReference="110" description="supply pressure" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" min="1e5" max="1e9" start="2e7"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="Pt" valueReference="111" description="tank pressure" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" min="0" max="1e8" start="0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="beta_e" valueReference="112" description="effective bulk modulus βe" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" min="1e6" max="1e11" start="1e9"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="Ct" valueReference="113" description="internal (cross-piston) leakage coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3/(s.Pa)" min="0" max="1e-9" start="2e-13"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="Q_nom" valueReference="120" description="valve nominal flow per metering edge at dp_nom and u_nom (10 l/min)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3/s" displayUnit="l/min" min="1e-9" max="1" start="1.6666666666666666e-4"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="dp_nom" valueReference="121" description="pressure drop per edge of the rating" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" min="1e3" max="1e9" start="3.5e6"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="u_nom" valueReference="122" description="command of the rating" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="1e-3" max="1e3" start="10"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="u_sat" valueReference="123" description="spool saturation: |x_v| ≤ u_sat" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="1e-3" max="1e3" start="10"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="tau_v" valueReference="124" description="spool time constant τv; 0 (and any value below 1e-6 s): the spool follows u at once" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="10" start="0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="dp_reg" valueReference="125" description="regularisation pressure of √|Δp| near Δp = 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" min="1" max="1e8" start="1e5"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="b" valueReference="130" description="viscous friction on the piston" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" max="1e7" start="2e3"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="m_piston" valueReference="131" description="mass of piston and rod" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="1e-3" max="1e4" start="3"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="J_link" valueReference="132" description="inertia of the link (with its load) about the joint" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" max="1e4" start="6"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="m_load" valueReference="133" description="mass of link and load, for gravity" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" max="1e4" start="20"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="r_load" valueReference="134" description="distance joint to centre of gravity (horizontal at θ = 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="10" start="0.45"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="g" valueReference="135" description="gravitational acceleration" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="-100" max="100" start="9.81"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="k_stop" valueReference="140" description="end-stop stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="1" max="1e10" start="1e8"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="d_stop" valueReference="141" description="end-stop damping (full at delta_stop)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" max="1e8" start="2e5"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="delta_stop" valueReference="142" description="penetration over which the end-stop damping ramps up from 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-9" max="1" start="1e-4"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="p_vap" valueReference="150" description="vapour bound (gauge, like Ps and Pt): pressures stay above it" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" min="-1e6" max="-1e3" start="-95000"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="p_cav" valueReference="151" description="band above p_vap in which the bulk modulus falls to 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" min="1" max="5e5" start="5e4"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="J1" valueReference="160" description="identified inertia of eq. 32" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s2/rad" min="1e-3" max="1e3" start="3.47"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="D1" valueReference="161" description="identified damping of eq. 32" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/rad" min="0" max="1e4" start="45.35"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="h" valueReference="162" description="load gain of eq. 35, Ψ = h·θ, in volts" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/rad" min="-1e4" max="1e4" start="1"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="F_gain" valueReference="163" description="force per volt by which F_ext enters eq. 32 (Section 5: 1 V ≈ 2500 N)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/V" min="1e-3" max="1e9" start="2500"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="rtol" valueReference="170" description="relative tolerance of the embedded Runge-Kutta pair (absolute ones scale with it)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-13" max="0.01" start="1e-6"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="h_max" valueReference="171" description="largest internal step" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" max="1e3" start="0.01"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="A1" valueReference="200" description="cap-side piston area" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m2"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="A2" valueReference="201" description="rod-side (annulus) piston area" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m2"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="kv" valueReference="202" description="valve flow gain = Q_nom/(u_nom·√dp_nom)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="m_eq" valueReference="203" description="equivalent mass at the piston m_piston + J_link/R²" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="kg"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="omega_h" valueReference="204" description="hydraulic natural frequency √(βe(A1²/V1 + A2²/V2)/m_eq) at theta_start" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="p_start" valueReference="205" description="initial pressure of both chambers (static equilibrium at u = 0)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Pa" displayUnit="MPa"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="der(x_p)" valueReference="300" description="time derivative of x_p" causality="local" variability="continuous">
      <Real derivative="6"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="der(v_p)" valueReference="301" description="time derivative of v_p" causality="local" variability="continuous">
      <Real derivative="7"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="der(p1)" valueReference="302" description="time derivative of p1" causality="local" variability="continuous">
      <Real derivative="8"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="der(p2)" valueReference="303" description="time derivative of p2" causality="local" variability="continuous">
      <Real derivative="9"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="der(x_v)" valueReference="304" description="time derivative of x_v" causality="local" variability="continuous">
      <Real derivative="10"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="4" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="5" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="6" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="7" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="8" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="9" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="10" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="11" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="12" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="13" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="14" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="52" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="53" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="54" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="55" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="56" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="57" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="58" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="59" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="60" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="61" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="62" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
