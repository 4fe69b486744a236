<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="tmf_ref24" guid="{014111f1-382d-3c8c-9c0c-5d027ae25e8a}" description="Thruster Management Function for layout &apos;ref24&apos; (24 thrusters): wrench allocation and pulse modulation" generationTool="tmf 0.1.0" version="0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="tmf" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N.s"><BaseUnit kg="1" m="1" s="-1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
    <Unit name="us"><BaseUnit s="1" factor="0.000001"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Allocator">
      <Enumeration>
        <Item name="pinv" value="1" description="PI of thesis section 2.3"/>
        <Item name="pinv_shift" value="2" description="PI1 of thesis section 2.3"/>
        <Item name="pinv_double" value="3" description="PI2 of thesis section 2.3"/>
        <Item name="ipi" value="4" description="IPI of thesis section 2.3"/>
        <Item name="lp" value="5" description="LP1 of thesis section 2.3"/>
        <Item name="lp_round" value="6" description="LP2 of thesis section 2.3"/>
        <Item name="lp_counter" value="7" description="LP3 of thesis section 2.3"/>
        <Item name="milp" value="8" description="MILP1 of thesis section 2.3"/>
        <Item name="milp_band" value="9" description="MILP2 of thesis section 2.3"/>
        <Item name="milp_tol" value="10" description="MILP3 of thesis section 2.3"/>
        <Item name="qp" value="11" description="QP of thesis section 2.3"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Modulator">
      <Enumeration>
        <Item name="ideal" value="1" description="no modulation: the assignment is the delivered thrust"/>
        <Item name="bang_bang" value="2" description="full-interval firing above u_cut (eq. 2.49)"/>
        <Item name="pwm" value="3" description="centred pulse of whole PWM slots (eqs. 2.50-2.54)"/>
        <Item name="pwpf" value="4" description="pulse-width pulse-frequency modulator (section 2.4.3)"/>
        <Item name="sigma_delta" value="5" description="first-order sigma-delta modulator (section 2.4.4)"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Control ticks and other events of the simulation"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stepSize="0.003"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="u_max" valueReference="0" description="Nominal thrust of every thruster" causality="parameter" variability="fixed" initial="exact"><Real unit="N" start="10"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="t_mib" valueReference="1" description="Minimal valve-open time (minimum impulse bit)" causality="parameter" variability="fixed" initial="exact"><Real unit="s" start="0.015"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="f_ctrl" valueReference="2" description="Control (allocation) frequency" causality="parameter" variability="fixed" initial="exact"><Real unit="Hz" start="3.3333333333333335"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="f_pwm" valueReference="3" description="PWM slot frequency, a whole multiple of f_ctrl (eq. 2.52)" causality="parameter" variability="fixed" initial="exact"><Real unit="Hz" start="333.3333333333333"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="allocator" valueReference="4" description="Allocation method (thesis section 2.3)" causality="parameter" variability="fixed" initial="exact"><Enumeration declaredType="Allocator" start="8"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="modulator" valueReference="5" description="Modulator (thesis section 2.4)" causality="parameter" variability="fixed" initial="exact"><Enumeration declaredType="Modulator" start="3"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="k1" valueReference="6" description="Fuel weight k1 per newton of thrust (eqs. 2.12, 2.16)" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="k2" valueReference="7" description="MILP weight k2 per active thruster (eq. 2.16)" causality="parameter" variability="fixed" initial="exact"><Real start="0.01"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="qp_k" valueReference="8" description="QP fuel weight k (eq. 2.41)" causality="parameter" variability="fixed" initial="exact"><Real start="0.01"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="qp_w_Fx" valueReference="9" description="QP wrench weight W for Fx (diagonal of W, eq. 2.39)" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="qp_w_Fy" valueReference="10" description="QP wrench weight W for Fy (diagonal of W, eq. 2.39)" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="qp_w_Fz" valueReference="11" description="QP wrench weight W for Fz (diagonal of W, eq. 2.39)" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="qp_w_Tx" valueReference="12" description="QP wrench weight W for Tx (diagonal of W, eq. 2.39)" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="qp_w_Ty" valueReference="13" description="QP wrench weight W for Ty (diagonal of W, eq. 2.39)" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="qp_w_Tz" valueReference="14" description="QP wrench weight W for Tz (diagonal of W, eq. 2.39)" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="milp_tol_force" valueReference="15" description="MILP3 tolerated force deviation (eq. 2.19)" causality="parameter" variability="fixed" initial="exact"><Real unit="N" start="0.1"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="milp_tol_torque" valueReference="16" description="MILP3 tolerated torque deviation (eq. 2.19)" causality="parameter" variability="fixed" initial="exact"><Real unit="N.m" start="0.1"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="c_num_fraction" valueReference="17" description="c_num of the big-M flags as a fraction of u_disc (eq. 2.23)" causality="parameter" variability="fixed" initial="exact"><Real start="0.01"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="u_cut" valueReference="18" description="Bang-bang cut-off u_cut (eq. 2.49)" causality="parameter" variability="fixed" initial="exact"><Real unit="N" start="0"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="r_min" valueReference="19" description="PWPF minimal input r_min as a fraction of u_max (eq. 2.64)" causality="parameter" variability="fixed" initial="exact"><Real start="0.1"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="Fx" valueReference="20" description="Commanded force Fx, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N" start="0"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="Fy" valueReference="21" description="Commanded force Fy, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N" start="0"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="Fz" valueReference="22" description="Commanded force Fz, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N" start="0"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="Tx" valueReference="23" description="Commanded torque Tx, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N.m" start="0"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="Ty" valueReference="24" description="Commanded torque Ty, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N.m" start="0"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="Tz" valueReference="25" description="Commanded torque Tz, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N.m" start="0"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="com_x" valueReference="26" description="Centre of mass x, body frame: torques, allocation, applied and planned wrench are about it (taken at the next control tick)" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="com_y" valueReference="27" description="Centre of mass y, body frame: torques, allocation, applied and planned wrench are about it (taken at the next control tick)" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="com_z" valueReference="28" description="Centre of mass z, body frame: torques, allocation, applied and planned wrench are about it (taken at the next control tick)" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 30 --><ScalarVariable name="applied_Fx" valueReference="29" description="Mean applied Fx over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 31 --><ScalarVariable name="applied_Fy" valueReference="30" description="Mean applied Fy over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 32 --><ScalarVariable name="applied_Fz" valueReference="31" description="Mean applied Fz over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 33 --><ScalarVariable name="applied_Tx" valueReference="32" description="Mean applied Tx over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 34 --><ScalarVariable name="applied_Ty" valueReference="33" description="Mean applied Ty over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 35 --><ScalarVariable name="applied_Tz" valueReference="34" description="Mean applied Tz over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 36 --><ScalarVariable name="planned_Fx" valueReference="35" description="Mean Fx the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 37 --><ScalarVariable name="planned_Fy" valueReference="36" description="Mean Fy the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 38 --><ScalarVariable name="planned_Fz" valueReference="37" description="Mean Fz the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 39 --><ScalarVariable name="planned_Tx" valueReference="38" description="Mean Tx the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 40 --><ScalarVariable name="planned_Ty" valueReference="39" description="Mean Ty the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 41 --><ScalarVariable name="planned_Tz" valueReference="40" description="Mean Tz the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 42 --><ScalarVariable name="fuel" valueReference="41" description="Total impulse of all thrusters" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 43 --><ScalarVariable name="n_on" valueReference="42" description="Number of open valves just before the communication point" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- 44 --><ScalarVariable name="valve_openings" valueReference="43" description="Cumulative off-to-on valve switches, all thrusters" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- 45 --><ScalarVariable name="status" valueReference="44" description="Allocation status: 0 ok, 1 dead-zone corrected, 2 outside envelope, 3 invalid input, 4 solver fallback" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- 46 --><ScalarVariable name="solve_time_us" valueReference="45" description="Wall-clock time of the current interval&apos;s allocation (not deterministic)" causality="output" variability="discrete" initial="calculated"><Real unit="us"/></ScalarVariable>
    <!-- 47 --><ScalarVariable name="thruster[1].available" valueReference="46" description="T1 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 48 --><ScalarVariable name="thruster[1].on" valueReference="47" description="T1 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 49 --><ScalarVariable name="thruster[1].thrust" valueReference="48" description="T1 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 50 --><ScalarVariable name="thruster[1].assigned" valueReference="49" description="T1 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 51 --><ScalarVariable name="thruster[1].impulse" valueReference="50" description="T1 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 52 --><ScalarVariable name="thruster[2].available" valueReference="51" description="T2 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 53 --><ScalarVariable name="thruster[2].on" valueReference="52" description="T2 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 54 --><ScalarVariable name="thruster[2].thrust" valueReference="53" description="T2 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 55 --><ScalarVariable name="thruster[2].assigned" valueReference="54" description="T2 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 56 --><ScalarVariable name="thruster[2].impulse" valueReference="55" description="T2 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 57 --><ScalarVariable name="thruster[3].available" valueReference="56" description="T3 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 58 --><ScalarVariable name="thruster[3].on" valueReference="57" description="T3 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 59 --><ScalarVariable name="thruster[3].thrust" valueReference="58" description="T3 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 60 --><ScalarVariable name="thruster[3].assigned" valueReference="59" description="T3 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 61 --><ScalarVariable name="thruster[3].impulse" valueReference="60" description="T3 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 62 --><ScalarVariable name="thruster[4].available" valueReference="61" description="T4 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 63 --><ScalarVariable name="thruster[4].on" valueReference="62" description="T4 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 64 --><ScalarVariable name="thruster[4].thrust" valueReference="63" description="T4 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 65 --><ScalarVariable name="thruster[4].assigned" valueReference="64" description="T4 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 66 --><ScalarVariable name="thruster[4].impulse" valueReference="65" description="T4 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 67 --><ScalarVariable name="thruster[5].available" valueReference="66" description="T5 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 68 --><ScalarVariable name="thruster[5].on" valueReference="67" description="T5 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 69 --><ScalarVariable name="thruster[5].thrust" valueReference="68" description="T5 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 70 --><ScalarVariable name="thruster[5].assigned" valueReference="69" description="T5 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 71 --><ScalarVariable name="thruster[5].impulse" valueReference="70" description="T5 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 72 --><ScalarVariable name="thruster[6].available" valueReference="71" description="T6 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 73 --><ScalarVariable name="thruster[6].on" valueReference="72" description="T6 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 74 --><ScalarVariable name="thruster[6].thrust" valueReference="73" description="T6 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 75 --><ScalarVariable name="thruster[6].assigned" valueReference="74" description="T6 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 76 --><ScalarVariable name="thruster[6].impulse" valueReference="75" description="T6 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 77 --><ScalarVariable name="thruster[7].available" valueReference="76" description="T7 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 78 --><ScalarVariable name="thruster[7].on" valueReference="77" description="T7 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 79 --><ScalarVariable name="thruster[7].thrust" valueReference="78" description="T7 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 80 --><ScalarVariable name="thruster[7].assigned" valueReference="79" description="T7 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 81 --><ScalarVariable name="thruster[7].impulse" valueReference="80" description="T7 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 82 --><ScalarVariable name="thruster[8].available" valueReference="81" description="T8 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 83 --><ScalarVariable name="thruster[8].on" valueReference="82" description="T8 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 84 --><ScalarVariable name="thruster[8].thrust" valueReference="83" description="T8 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 85 --><ScalarVariable name="thruster[8].assigned" valueReference="84" description="T8 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 86 --><ScalarVariable name="thruster[8].impulse" valueReference="85" description="T8 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 87 --><ScalarVariable name="thruster[9].available" valueReference="86" description="T9 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 88 --><ScalarVariable name="thruster[9].on" valueReference="87" description="T9 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 89 --><ScalarVariable name="thruster[9].thrust" valueReference="88" description="T9 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 90 --><ScalarVariable name="thruster[9].assigned" valueReference="89" description="T9 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 91 --><ScalarVariable name="thruster[9].impulse" valueReference="90" description="T9 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 92 --><ScalarVariable name="thruster[10].available" valueReference="91" description="T10 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 93 --><ScalarVariable name="thruster[10].on" valueReference="92" description="T10 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 94 --><ScalarVariable name="thruster[10].thrust" valueReference="93" description="T10 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 95 --><ScalarVariable name="thruster[10].assigned" valueReference="94" description="T10 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 96 --><ScalarVariable name="thruster[10].impulse" valueReference="95" description="T10 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 97 --><ScalarVariable name="thruster[11].available" valueReference="96" description="T11 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 98 --><ScalarVariable name="thruster[11].on" valueReference="97" description="T11 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 99 --><ScalarVariable name="thruster[11].thrust" valueReference="98" description="T11 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 100 --><ScalarVariable name="thruster[11].assigned" valueReference="99" description="T11 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 101 --><ScalarVariable name="thruster[11].impulse" valueReference="100" description="T11 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 102 --><ScalarVariable name="thruster[12].available" valueReference="101" description="T12 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 103 --><ScalarVariable name="thruster[12].on" valueReference="102" description="T12 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 104 --><ScalarVariable name="thruster[12].thrust" valueReference="103" description="T12 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 105 --><ScalarVariable name="thruster[12].assigned" valueReference="104" description="T12 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 106 --><ScalarVariable name="thruster[12].impulse" valueReference="105" description="T12 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 107 --><ScalarVariable name="thruster[13].available" valueReference="106" description="T13 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 108 --><ScalarVariable name="thruster[13].on" valueReference="107" description="T13 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 109 --><ScalarVariable name="thruster[13].thrust" valueReference="108" description="T13 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 110 --><ScalarVariable name="thruster[13].assigned" valueReference="109" description="T13 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 111 --><ScalarVariable name="thruster[13].impulse" valueReference="110" description="T13 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 112 --><ScalarVariable name="thruster[14].available" valueReference="111" description="T14 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 113 --><ScalarVariable name="thruster[14].on" valueReference="112" description="T14 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 114 --><ScalarVariable name="thruster[14].thrust" valueReference="113" description="T14 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 115 --><ScalarVariable name="thruster[14].assigned" valueReference="114" description="T14 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 116 --><ScalarVariable name="thruster[14].impulse" valueReference="115" description="T14 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 117 --><ScalarVariable name="thruster[15].available" valueReference="116" description="T15 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 118 --><ScalarVariable name="thruster[15].on" valueReference="117" description="T15 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 119 --><ScalarVariable name="thruster[15].thrust" valueReference="118" description="T15 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 120 --><ScalarVariable name="thruster[15].assigned" valueReference="119" description="T15 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 121 --><ScalarVariable name="thruster[15].impulse" valueReference="120" description="T15 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 122 --><ScalarVariable name="thruster[16].available" valueReference="121" description="T16 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 123 --><ScalarVariable name="thruster[16].on" valueReference="122" description="T16 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 124 --><ScalarVariable name="thruster[16].thrust" valueReference="123" description="T16 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 125 --><ScalarVariable name="thruster[16].assigned" valueReference="124" description="T16 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 126 --><ScalarVariable name="thruster[16].impulse" valueReference="125" description="T16 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 127 --><ScalarVariable name="thruster[17].available" valueReference="126" description="T17 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 128 --><ScalarVariable name="thruster[17].on" valueReference="127" description="T17 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 129 --><ScalarVariable name="thruster[17].thrust" valueReference="128" description="T17 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 130 --><ScalarVariable name="thruster[17].assigned" valueReference="129" description="T17 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 131 --><ScalarVariable name="thruster[17].impulse" valueReference="130" description="T17 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 132 --><ScalarVariable name="thruster[18].available" valueReference="131" description="T18 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 133 --><ScalarVariable name="thruster[18].on" valueReference="132" description="T18 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 134 --><ScalarVariable name="thruster[18].thrust" valueReference="133" description="T18 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 135 --><ScalarVariable name="thruster[18].assigned" valueReference="134" description="T18 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 136 --><ScalarVariable name="thruster[18].impulse" valueReference="135" description="T18 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 137 --><ScalarVariable name="thruster[19].available" valueReference="136" description="T19 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 138 --><ScalarVariable name="thruster[19].on" valueReference="137" description="T19 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 139 --><ScalarVariable name="thruster[19].thrust" valueReference="138" description="T19 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 140 --><ScalarVariable name="thruster[19].assigned" valueReference="139" description="T19 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 141 --><ScalarVariable name="thruster[19].impulse" valueReference="140" description="T19 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 142 --><ScalarVariable name="thruster[20].available" valueReference="141" description="T20 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 143 --><ScalarVariable name="thruster[20].on" valueReference="142" description="T20 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 144 --><ScalarVariable name="thruster[20].thrust" valueReference="143" description="T20 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 145 --><ScalarVariable name="thruster[20].assigned" valueReference="144" description="T20 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 146 --><ScalarVariable name="thruster[20].impulse" valueReference="145" description="T20 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 147 --><ScalarVariable name="thruster[21].available" valueReference="146" description="T21 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 148 --><ScalarVariable name="thruster[21].on" valueReference="147" description="T21 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 149 --><ScalarVariable name="thruster[21].thrust" valueReference="148" description="T21 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 150 --><ScalarVariable name="thruster[21].assigned" valueReference="149" description="T21 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 151 --><ScalarVariable name="thruster[21].impulse" valueReference="150" description="T21 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 152 --><ScalarVariable name="thruster[22].available" valueReference="151" description="T22 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 153 --><ScalarVariable name="thruster[22].on" valueReference="152" description="T22 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 154 --><ScalarVariable name="thruster[22].thrust" valueReference="153" description="T22 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 155 --><ScalarVariable name="thruster[22].assigned" valueReference="154" description="T22 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 156 --><ScalarVariable name="thruster[22].impulse" valueReference="155" description="T22 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 157 --><ScalarVariable name="thruster[23].available" valueReference="156" description="T23 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 158 --><ScalarVariable name="thruster[23].on" valueReference="157" description="T23 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 159 --><ScalarVariable name="thruster[23].thrust" valueReference="158" description="T23 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 160 --><ScalarVariable name="thruster[23].assigned" valueReference="159" description="T23 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 161 --><ScalarVariable name="thruster[23].impulse" valueReference="160" description="T23 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 162 --><ScalarVariable name="thruster[24].available" valueReference="161" description="T24 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 163 --><ScalarVariable name="thruster[24].on" valueReference="162" description="T24 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 164 --><ScalarVariable name="thruster[24].thrust" valueReference="163" description="T24 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 165 --><ScalarVariable name="thruster[24].assigned" valueReference="164" description="T24 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 166 --><ScalarVariable name="thruster[24].impulse" valueReference="165" description="T24 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
      <Unknown index="121" dependencies=""/>
      <Unknown index="123" dependencies=""/>
      <Unknown index="124" dependencies=""/>
      <Unknown index="125" dependencies=""/>
      <Unknown index="126" dependencies=""/>
      <Unknown index="128" dependencies=""/>
      <Unknown index="129" dependencies=""/>
      <Unknown index="130" dependencies=""/>
      <Unknown index="131" dependencies=""/>
      <Unknown index="133" dependencies=""/>
      <Unknown index="134" dependencies=""/>
      <Unknown index="135" dependencies=""/>
      <Unknown index="136" dependencies=""/>
      <Unknown index="138" dependencies=""/>
      <Unknown index="139" dependencies=""/>
      <Unknown index="140" dependencies=""/>
      <Unknown index="141" dependencies=""/>
      <Unknown index="143" dependencies=""/>
      <Unknown index="144" dependencies=""/>
      <Unknown index="145" dependencies=""/>
      <Unknown index="146" dependencies=""/>
      <Unknown index="148" dependencies=""/>
      <Unknown index="149" dependencies=""/>
      <Unknown index="150" dependencies=""/>
      <Unknown index="151" dependencies=""/>
      <Unknown index="153" dependencies=""/>
      <Unknown index="154" dependencies=""/>
      <Unknown index="155" dependencies=""/>
      <Unknown index="156" dependencies=""/>
      <Unknown index="158" dependencies=""/>
      <Unknown index="159" dependencies=""/>
      <Unknown index="160" dependencies=""/>
      <Unknown index="161" dependencies=""/>
      <Unknown index="163" dependencies=""/>
      <Unknown index="164" dependencies=""/>
      <Unknown index="165" dependencies=""/>
      <Unknown index="166" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
      <Unknown index="121" dependencies=""/>
      <Unknown index="123" dependencies=""/>
      <Unknown index="124" dependencies=""/>
      <Unknown index="125" dependencies=""/>
      <Unknown index="126" dependencies=""/>
      <Unknown index="128" dependencies=""/>
      <Unknown index="129" dependencies=""/>
      <Unknown index="130" dependencies=""/>
      <Unknown index="131" dependencies=""/>
      <Unknown index="133" dependencies=""/>
      <Unknown index="134" dependencies=""/>
      <Unknown index="135" dependencies=""/>
      <Unknown index="136" dependencies=""/>
      <Unknown index="138" dependencies=""/>
      <Unknown index="139" dependencies=""/>
      <Unknown index="140" dependencies=""/>
      <Unknown index="141" dependencies=""/>
      <Unknown index="143" dependencies=""/>
      <Unknown index="144" dependencies=""/>
      <Unknown index="145" dependencies=""/>
      <Unknown index="146" dependencies=""/>
      <Unknown index="148" dependencies=""/>
      <Unknown index="149" dependencies=""/>
      <Unknown index="150" dependencies=""/>
      <Unknown index="151" dependencies=""/>
      <Unknown index="153" dependencies=""/>
      <Unknown index="154" dependencies=""/>
      <Unknown index="155" dependencies=""/>
      <Unknown index="156" dependencies=""/>
      <Unknown index="158" dependencies=""/>
      <Unknown index="159" dependencies=""/>
      <Unknown index="160" dependencies=""/>
      <Unknown index="161" dependencies=""/>
      <Unknown index="163" dependencies=""/>
      <Unknown index="164" dependencies=""/>
      <Unknown index="165" dependencies=""/>
      <Unknown index="166" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
