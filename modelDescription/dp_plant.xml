<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="dp_plant" guid="{f6f68e57-2479-af19-4cec-e3317d0aa724}" description="The drilling vessel Pelican in wind, waves and current with seven controllable-pitch propulsors and its sensors (low- and wave-frequency motions)" author="dp-sim developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="fmi2-export 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="dp_plant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="kt" factor="1.9438444924406046"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
      <DisplayUnit name="t" factor="0.00010197162129779283"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="kN.m" factor="0.001"/>
      <DisplayUnit name="t.m" factor="0.00010197162129779283"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
      <DisplayUnit name="kW" factor="0.001"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error (illegal calls, bad values)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal (panics inside the model)"/>
    <Category name="logEvents" description="Model events: sensor updates, degraded timing, saturation, data loaded"/>
    <Category name="logCalls" description="Every FMI call with its arguments (verbose)"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="3600.0" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="vessel.data" valueReference="0" description="Vessel data set (TOML): a path inside the FMU's resources, or an absolute path" causality="parameter" variability="fixed" initial="exact">
      <String start="vessels/pelican/vessel.toml"/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="1" description="Seed of the waves, gusts, current variation and sensor noise" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="0" max="2147483647"/>
    </ScalarVariable>
    <ScalarVariable name="env.hs" valueReference="2" description="Significant wave height" causality="parameter" variability="fixed" initial="exact">
      <Real start="4.9" unit="m" min="0.0" max="25.0"/>
    </ScalarVariable>
    <ScalarVariable name="env.t_mean" valueReference="3" description="Wave period: mean period T1 or zero-crossing period Tz (env.period_def)" causality="parameter" variability="fixed" initial="exact">
      <Real start="12.0" unit="s" min="2.0" max="40.0"/>
    </ScalarVariable>
    <ScalarVariable name="env.period_def" valueReference="4" description="Which period env.t_mean is: 1 = mean period T1 (ITTC), 2 = zero-crossing period Tz" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="1" max="2"/>
    </ScalarVariable>
    <ScalarVariable name="env.wave_dir" valueReference="5" description="Direction in which the waves travel, clockwise from north (ship heading north: 180 deg is head seas)" causality="parameter" variability="fixed" initial="exact">
      <Real start="2.6179938779914944" unit="rad" displayUnit="deg" min="-6.283185307179586" max="6.283185307179586"/>
    </ScalarVariable>
    <ScalarVariable name="env.wave_components" valueReference="6" description="Number of wave components (one random frequency per bin; 400 over 0.2-2.0 rad/s resolves the slowly varying drift: see docs/report)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="400" min="10" max="5000"/>
    </ScalarVariable>
    <ScalarVariable name="env.wave_omega_min" valueReference="7" description="Lowest wave frequency" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2" unit="rad/s" min="0.01" max="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="env.wave_omega_max" valueReference="8" description="Highest wave frequency" causality="parameter" variability="fixed" initial="exact">
      <Real start="2.0" unit="rad/s" min="0.02" max="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="env.current_speed" valueReference="9" description="Current speed over ground" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.028888888888889" unit="m/s" displayUnit="kt" min="0.0" max="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="env.current_dir" valueReference="10" description="Direction in which the current flows, clockwise from north" causality="parameter" variability="tunable" initial="exact">
      <Real start="3.6651914291880923" unit="rad" displayUnit="deg" min="-6.283185307179586" max="6.283185307179586"/>
    </ScalarVariable>
    <ScalarVariable name="env.current_var" valueReference="11" description="Slow current variation: standard deviation of speed (fraction) and direction (rad); 0 = constant" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="env.current_tau" valueReference="12" description="Time constant of the slow current variation" causality="parameter" variability="fixed" initial="exact">
      <Real start="1800.0" unit="s" min="10.0" max="1000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="env.wind_speed" valueReference="13" description="One-hour mean wind speed at env.wind_height" causality="parameter" variability="tunable" initial="exact">
      <Real start="23.150000000000002" unit="m/s" displayUnit="kt" min="0.0" max="80.0"/>
    </ScalarVariable>
    <ScalarVariable name="env.wind_dir" valueReference="14" description="Direction in which the wind travels, clockwise from north" causality="parameter" variability="tunable" initial="exact">
      <Real start="2.6179938779914944" unit="rad" displayUnit="deg" min="-6.283185307179586" max="6.283185307179586"/>
    </ScalarVariable>
    <ScalarVariable name="env.wind_dir_var" valueReference="15" description="Wind direction variation: the transverse gust keeps the direction within this band (3 sigma)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3490658503988659" unit="rad" displayUnit="deg" min="0.0" max="1.3962634015954636"/>
    </ScalarVariable>
    <ScalarVariable name="env.wind_gusts" valueReference="16" description="Gusts on (longitudinal and transverse, spectrum env.gust_spectrum)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="env.gust_spectrum" valueReference="17" description="Gust spectrum: davenport (1961, the paper's era; default), harris (1971) or npd (ISO 19901-1)" causality="parameter" variability="fixed" initial="exact">
      <String start="davenport"/>
    </ScalarVariable>
    <ScalarVariable name="env.wind_height" valueReference="18" description="Reference height of the wind speed" causality="parameter" variability="fixed" initial="exact">
      <Real start="10.0" unit="m" min="1.0" max="200.0"/>
    </ScalarVariable>
    <ScalarVariable name="site.water_depth" valueReference="19" description="Water depth (finite-depth waves: the Doppler shift, the wave-frequency motions and the drift; the acoustic noise; radial limit 6 % of it)" causality="parameter" variability="fixed" initial="exact">
      <Real start="100.0" unit="m" min="5.0" max="5000.0"/>
    </ScalarVariable>
    <ScalarVariable name="transponder.north" valueReference="20" description="Seabed transponder north of the well-head" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="m" min="-10000.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="transponder.east" valueReference="21" description="Seabed transponder east of the well-head" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="m" min="-10000.0" max="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.north" valueReference="22" description="Initial CoG position north of the well-head" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="m" min="-100000.0" max="100000.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.east" valueReference="23" description="Initial CoG position east of the well-head" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="m" min="-100000.0" max="100000.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.heading" valueReference="24" description="Initial heading, clockwise from north" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="rad" displayUnit="deg" min="-6.283185307179586" max="6.283185307179586"/>
    </ScalarVariable>
    <ScalarVariable name="init.u" valueReference="25" description="Initial surge velocity over ground" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="m/s" displayUnit="kt" min="-10.0" max="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.v" valueReference="26" description="Initial sway velocity over ground" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="m/s" displayUnit="kt" min="-10.0" max="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.r" valueReference="27" description="Initial yaw rate" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="rad/s" displayUnit="deg/s" min="-1.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.pd_prop_1" valueReference="28" description="Initial pitch-diameter ratio of prop_1 (a restart with the propulsors already set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="1" min="-1.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.pd_prop_2" valueReference="29" description="Initial pitch-diameter ratio of prop_2 (a restart with the propulsors already set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="1" min="-1.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.pd_bow_1" valueReference="30" description="Initial pitch-diameter ratio of bow_1 (a restart with the propulsors already set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="1" min="-1.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.pd_bow_2" valueReference="31" description="Initial pitch-diameter ratio of bow_2 (a restart with the propulsors already set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="1" min="-1.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.pd_bow_3" valueReference="32" description="Initial pitch-diameter ratio of bow_3 (a restart with the propulsors already set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="1" min="-1.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.pd_stern_1" valueReference="33" description="Initial pitch-diameter ratio of stern_1 (a restart with the propulsors already set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="1" min="-1.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="init.pd_stern_2" valueReference="34" description="Initial pitch-diameter ratio of stern_2 (a restart with the propulsors already set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="1" min="-1.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="sim.dt" valueReference="35" description="Internal integration step (RK4); sensor periods must be multiples of it; a communication point within 1e-6 sim.dt of its grid counts as the grid point" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.1" unit="s" min="0.001" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.acoustic_period" valueReference="36" description="Acoustic position update period" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5" unit="s" min="0.001" max="60.0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.acoustic_noise" valueReference="37" description="Acoustic position noise, standard deviation per axis, at the water depth sensor.acoustic_noise_depth; it grows in proportion to depth (the slant range)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3" unit="m" min="0.0" max="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.acoustic_noise_depth" valueReference="38" description="Water depth at which sensor.acoustic_noise holds (0: the same noise at every depth)" causality="parameter" variability="fixed" initial="exact">
      <Real start="100.0" unit="m" min="0.0" max="5000.0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.acoustic_available" valueReference="39" description="The acoustic position reference delivers fixes (false: a dropout; sensor.pos_x/y hold the last fix and sensor.pos_valid is false)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.wind_available" valueReference="40" description="The anemometer works (false: it has failed and reads no wind, 0 m/s at 0 rad)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.gyro_noise" valueReference="41" description="Gyro-compass noise, standard deviation" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0008726646259971648" unit="rad" displayUnit="deg" min="0.0" max="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.wind_speed_noise" valueReference="42" description="Anemometer speed noise, standard deviation" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3" unit="m/s" displayUnit="kt" min="0.0" max="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.wind_dir_noise" valueReference="43" description="Anemometer direction noise, standard deviation" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.03490658503988659" unit="rad" displayUnit="deg" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="avail.prop_1" valueReference="44" description="Unit prop_1 available (false: failed or stopped, no thrust, no power)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.prop_2" valueReference="45" description="Unit prop_2 available (false: failed or stopped, no thrust, no power)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.bow_1" valueReference="46" description="Unit bow_1 available (false: failed or stopped, no thrust, no power)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.bow_2" valueReference="47" description="Unit bow_2 available (false: failed or stopped, no thrust, no power)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.bow_3" valueReference="48" description="Unit bow_3 available (false: failed or stopped, no thrust, no power)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.stern_1" valueReference="49" description="Unit stern_1 available (false: failed or stopped, no thrust, no power)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="avail.stern_2" valueReference="50" description="Unit stern_2 available (false: failed or stopped, no thrust, no power)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="limit.prop_1" valueReference="51" description="Thrust limit of prop_1, fraction of its rated thrust" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.0" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="limit.prop_2" valueReference="52" description="Thrust limit of prop_2, fraction of its rated thrust" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.0" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="limit.bow_1" valueReference="53" description="Thrust limit of bow_1, fraction of its rated thrust" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.0" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="limit.bow_2" valueReference="54" description="Thrust limit of bow_2, fraction of its rated thrust" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.0" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="limit.bow_3" valueReference="55" description="Thrust limit of bow_3, fraction of its rated thrust" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.0" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="limit.stern_1" valueReference="56" description="Thrust limit of stern_1, fraction of its rated thrust" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.0" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="limit.stern_2" valueReference="57" description="Thrust limit of stern_2, fraction of its rated thrust" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.0" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_prop_1" valueReference="58" description="Pitch-diameter ratio command of prop_1" causality="input" variability="continuous">
      <Real start="0.0" unit="1" min="-2.0" max="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_prop_2" valueReference="59" description="Pitch-diameter ratio command of prop_2" causality="input" variability="continuous">
      <Real start="0.0" unit="1" min="-2.0" max="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_bow_1" valueReference="60" description="Pitch-diameter ratio command of bow_1" causality="input" variability="continuous">
      <Real start="0.0" unit="1" min="-2.0" max="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_bow_2" valueReference="61" description="Pitch-diameter ratio command of bow_2" causality="input" variability="continuous">
      <Real start="0.0" unit="1" min="-2.0" max="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_bow_3" valueReference="62" description="Pitch-diameter ratio command of bow_3" causality="input" variability="continuous">
      <Real start="0.0" unit="1" min="-2.0" max="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_stern_1" valueReference="63" description="Pitch-diameter ratio command of stern_1" causality="input" variability="continuous">
      <Real start="0.0" unit="1" min="-2.0" max="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="cmd.pd_stern_2" valueReference="64" description="Pitch-diameter ratio command of stern_2" causality="input" variability="continuous">
      <Real start="0.0" unit="1" min="-2.0" max="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.pos_x" valueReference="65" description="Acoustic position of the CoG relative to the transponder, ship x axis (2 Hz, held)" causality="output" variability="discrete">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.pos_y" valueReference="66" description="Acoustic position of the CoG relative to the transponder, ship y axis (2 Hz, held)" causality="output" variability="discrete">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.pos_valid" valueReference="67" description="The acoustic reference's own validity flag (false during a dropout)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="sensor.heading" valueReference="68" description="Gyro-compass heading, -180..180 deg" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.wind_speed" valueReference="69" description="Measured relative wind speed" causality="output" variability="continuous">
      <Real unit="m/s" displayUnit="kt"/>
    </ScalarVariable>
    <ScalarVariable name="sensor.wind_dir" valueReference="70" description="Measured relative wind direction: where the wind travels relative to the bow, clockwise (head wind 180 deg)" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="ship.north" valueReference="71" description="CoG north of the well-head, low plus wave frequency" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="ship.east" valueReference="72" description="CoG east of the well-head, low plus wave frequency" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="ship.heading" valueReference="73" description="Heading, low plus wave frequency, -180..180 deg" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="ship.north_lf" valueReference="74" description="Low-frequency CoG north" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="ship.east_lf" valueReference="75" description="Low-frequency CoG east" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="ship.heading_lf" valueReference="76" description="Low-frequency heading" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="ship.surge_wf" valueReference="77" description="Wave-frequency surge motion" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="ship.sway_wf" valueReference="78" description="Wave-frequency sway motion" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="ship.yaw_wf" valueReference="79" description="Wave-frequency yaw motion" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="ship.u" valueReference="80" description="Surge velocity over ground (low frequency)" causality="output" variability="continuous">
      <Real unit="m/s" displayUnit="kt"/>
    </ScalarVariable>
    <ScalarVariable name="ship.v" valueReference="81" description="Sway velocity over ground (low frequency)" causality="output" variability="continuous">
      <Real unit="m/s" displayUnit="kt"/>
    </ScalarVariable>
    <ScalarVariable name="ship.r" valueReference="82" description="Yaw rate (low frequency)" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="ship.radial_error" valueReference="83" description="Horizontal distance of the CoG from the well-head" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="pitch.prop_1" valueReference="84" description="Actual pitch-diameter ratio of prop_1" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="pitch.prop_2" valueReference="85" description="Actual pitch-diameter ratio of prop_2" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="pitch.bow_1" valueReference="86" description="Actual pitch-diameter ratio of bow_1" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="pitch.bow_2" valueReference="87" description="Actual pitch-diameter ratio of bow_2" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="pitch.bow_3" valueReference="88" description="Actual pitch-diameter ratio of bow_3" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="pitch.stern_1" valueReference="89" description="Actual pitch-diameter ratio of stern_1" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="pitch.stern_2" valueReference="90" description="Actual pitch-diameter ratio of stern_2" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="thrust.prop_1" valueReference="91" description="Thrust of prop_1 along its axis (x for propellers, y for tunnels)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust.prop_2" valueReference="92" description="Thrust of prop_2 along its axis (x for propellers, y for tunnels)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust.bow_1" valueReference="93" description="Thrust of bow_1 along its axis (x for propellers, y for tunnels)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust.bow_2" valueReference="94" description="Thrust of bow_2 along its axis (x for propellers, y for tunnels)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust.bow_3" valueReference="95" description="Thrust of bow_3 along its axis (x for propellers, y for tunnels)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust.stern_1" valueReference="96" description="Thrust of stern_1 along its axis (x for propellers, y for tunnels)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="thrust.stern_2" valueReference="97" description="Thrust of stern_2 along its axis (x for propellers, y for tunnels)" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="power.prop_1" valueReference="98" description="Shaft power of prop_1" causality="output" variability="continuous">
      <Real unit="W" displayUnit="kW"/>
    </ScalarVariable>
    <ScalarVariable name="power.prop_2" valueReference="99" description="Shaft power of prop_2" causality="output" variability="continuous">
      <Real unit="W" displayUnit="kW"/>
    </ScalarVariable>
    <ScalarVariable name="power.bow_1" valueReference="100" description="Shaft power of bow_1" causality="output" variability="continuous">
      <Real unit="W" displayUnit="kW"/>
    </ScalarVariable>
    <ScalarVariable name="power.bow_2" valueReference="101" description="Shaft power of bow_2" causality="output" variability="continuous">
      <Real unit="W" displayUnit="kW"/>
    </ScalarVariable>
    <ScalarVariable name="power.bow_3" valueReference="102" description="Shaft power of bow_3" causality="output" variability="continuous">
      <Real unit="W" displayUnit="kW"/>
    </ScalarVariable>
    <ScalarVariable name="power.stern_1" valueReference="103" description="Shaft power of stern_1" causality="output" variability="continuous">
      <Real unit="W" displayUnit="kW"/>
    </ScalarVariable>
    <ScalarVariable name="power.stern_2" valueReference="104" description="Shaft power of stern_2" causality="output" variability="continuous">
      <Real unit="W" displayUnit="kW"/>
    </ScalarVariable>
    <ScalarVariable name="power.total" valueReference="105" description="Total shaft power of all propulsors (the paper's channel 8)" causality="output" variability="continuous">
      <Real unit="W" displayUnit="kW"/>
    </ScalarVariable>
    <ScalarVariable name="load.thrust_x" valueReference="106" description="Propulsor force, ship x" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="load.thrust_y" valueReference="107" description="Propulsor force, ship y" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="load.thrust_n" valueReference="108" description="Propulsor moment about z" causality="output" variability="continuous">
      <Real unit="N.m" displayUnit="kN.m"/>
    </ScalarVariable>
    <ScalarVariable name="load.wind_x" valueReference="109" description="Wind force, ship x" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="load.wind_y" valueReference="110" description="Wind force, ship y" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="load.wind_n" valueReference="111" description="Wind moment about z" causality="output" variability="continuous">
      <Real unit="N.m" displayUnit="kN.m"/>
    </ScalarVariable>
    <ScalarVariable name="load.current_x" valueReference="112" description="Hydrodynamic force of the flow relative to the hull (current tables, cross flow, damping, added-mass Coriolis), ship x" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="load.current_y" valueReference="113" description="Hydrodynamic force of the flow relative to the hull (current tables, cross flow, damping, added-mass Coriolis), ship y" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="load.current_n" valueReference="114" description="Hydrodynamic moment of the flow relative to the hull, including the Munk moment -(a22 - a11) u_r v_r" causality="output" variability="continuous">
      <Real unit="N.m" displayUnit="kN.m"/>
    </ScalarVariable>
    <ScalarVariable name="load.drift_x" valueReference="115" description="Slowly varying wave drift force, ship x" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="load.drift_y" valueReference="116" description="Slowly varying wave drift force, ship y" causality="output" variability="continuous">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <ScalarVariable name="load.drift_n" valueReference="117" description="Slowly varying wave drift moment about z" causality="output" variability="continuous">
      <Real unit="N.m" displayUnit="kN.m"/>
    </ScalarVariable>
    <ScalarVariable name="wave.elevation" valueReference="118" description="Wave elevation at the CoG" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="wind.speed" valueReference="119" description="True wind speed at the ship, with gusts" causality="output" variability="continuous">
      <Real unit="m/s" displayUnit="kt"/>
    </ScalarVariable>
    <ScalarVariable name="wind.dir" valueReference="120" description="True wind direction (where it travels), clockwise from north" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
      <Unknown index="121" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="66" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="67" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="68" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="69" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="70" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="71" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="72" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="73" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="74" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="75" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="76" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="77" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="78" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="79" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="80" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="81" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="82" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="83" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="84" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="85" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="86" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="87" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="88" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="89" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="90" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="91" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="92" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="93" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="94" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="95" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="96" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="97" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="98" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="99" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="100" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="101" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="102" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="103" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="104" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="105" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="106" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="107" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="108" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="109" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="110" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="111" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="112" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="113" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="114" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="115" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="116" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="117" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="118" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="119" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="120" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
      <Unknown index="121" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
