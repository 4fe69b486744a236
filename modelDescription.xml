<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="tmf_ref24" guid="{89728c6a-89bd-00f4-dda6-7c64049585bf}" description="Thruster Management Function for layout &apos;ref24&apos; (24 thrusters): wrench allocation and pulse modulation" generationTool="tmf 0.1.0" version="0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="tmf" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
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
    <!-- 21 --><ScalarVariable name="milp_node_limit" valueReference="20" description="MILP work bound in node LPs per solve, 0 = unlimited (exact); when reached, the best assignment found so far is used (status 5 suboptimal)" causality="parameter" variability="fixed" initial="exact"><Integer start="0"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="Fx" valueReference="21" description="Commanded force Fx, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N" start="0"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="Fy" valueReference="22" description="Commanded force Fy, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N" start="0"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="Fz" valueReference="23" description="Commanded force Fz, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N" start="0"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="Tx" valueReference="24" description="Commanded torque Tx, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N.m" start="0"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="Ty" valueReference="25" description="Commanded torque Ty, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N.m" start="0"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="Tz" valueReference="26" description="Commanded torque Tz, body frame (sampled at control ticks)" causality="input" variability="continuous"><Real unit="N.m" start="0"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="applied_Fx" valueReference="27" description="Mean applied Fx over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="applied_Fy" valueReference="28" description="Mean applied Fy over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 30 --><ScalarVariable name="applied_Fz" valueReference="29" description="Mean applied Fz over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 31 --><ScalarVariable name="applied_Tx" valueReference="30" description="Mean applied Tx over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 32 --><ScalarVariable name="applied_Ty" valueReference="31" description="Mean applied Ty over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 33 --><ScalarVariable name="applied_Tz" valueReference="32" description="Mean applied Tz over the last communication step, body frame" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 34 --><ScalarVariable name="planned_Fx" valueReference="33" description="Mean Fx the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 35 --><ScalarVariable name="planned_Fy" valueReference="34" description="Mean Fy the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 36 --><ScalarVariable name="planned_Fz" valueReference="35" description="Mean Fz the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 37 --><ScalarVariable name="planned_Tx" valueReference="36" description="Mean Tx the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 38 --><ScalarVariable name="planned_Ty" valueReference="37" description="Mean Ty the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 39 --><ScalarVariable name="planned_Tz" valueReference="38" description="Mean Tz the current control interval delivers (eq. 2.46), body frame" causality="output" variability="discrete" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 40 --><ScalarVariable name="fuel" valueReference="39" description="Total impulse of all thrusters" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 41 --><ScalarVariable name="n_on" valueReference="40" description="Number of open valves just before the communication point" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- 42 --><ScalarVariable name="valve_openings" valueReference="41" description="Cumulative off-to-on valve switches, all thrusters" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- 43 --><ScalarVariable name="status" valueReference="42" description="Allocation status: 0 ok, 1 dead-zone corrected, 2 outside envelope, 3 invalid input, 4 solver fallback, 5 suboptimal (milp_node_limit reached)" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- 44 --><ScalarVariable name="solve_time_us" valueReference="43" description="Wall-clock time of the current interval&apos;s allocation (not deterministic)" causality="output" variability="discrete" initial="calculated"><Real unit="us"/></ScalarVariable>
    <!-- 45 --><ScalarVariable name="thruster[1].available" valueReference="44" description="T1 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 46 --><ScalarVariable name="thruster[1].on" valueReference="45" description="T1 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 47 --><ScalarVariable name="thruster[1].thrust" valueReference="46" description="T1 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 48 --><ScalarVariable name="thruster[1].assigned" valueReference="47" description="T1 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 49 --><ScalarVariable name="thruster[1].impulse" valueReference="48" description="T1 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 50 --><ScalarVariable name="thruster[2].available" valueReference="49" description="T2 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 51 --><ScalarVariable name="thruster[2].on" valueReference="50" description="T2 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 52 --><ScalarVariable name="thruster[2].thrust" valueReference="51" description="T2 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 53 --><ScalarVariable name="thruster[2].assigned" valueReference="52" description="T2 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 54 --><ScalarVariable name="thruster[2].impulse" valueReference="53" description="T2 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 55 --><ScalarVariable name="thruster[3].available" valueReference="54" description="T3 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 56 --><ScalarVariable name="thruster[3].on" valueReference="55" description="T3 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 57 --><ScalarVariable name="thruster[3].thrust" valueReference="56" description="T3 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 58 --><ScalarVariable name="thruster[3].assigned" valueReference="57" description="T3 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 59 --><ScalarVariable name="thruster[3].impulse" valueReference="58" description="T3 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 60 --><ScalarVariable name="thruster[4].available" valueReference="59" description="T4 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 61 --><ScalarVariable name="thruster[4].on" valueReference="60" description="T4 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 62 --><ScalarVariable name="thruster[4].thrust" valueReference="61" description="T4 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 63 --><ScalarVariable name="thruster[4].assigned" valueReference="62" description="T4 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 64 --><ScalarVariable name="thruster[4].impulse" valueReference="63" description="T4 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 65 --><ScalarVariable name="thruster[5].available" valueReference="64" description="T5 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 66 --><ScalarVariable name="thruster[5].on" valueReference="65" description="T5 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 67 --><ScalarVariable name="thruster[5].thrust" valueReference="66" description="T5 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 68 --><ScalarVariable name="thruster[5].assigned" valueReference="67" description="T5 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 69 --><ScalarVariable name="thruster[5].impulse" valueReference="68" description="T5 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 70 --><ScalarVariable name="thruster[6].available" valueReference="69" description="T6 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 71 --><ScalarVariable name="thruster[6].on" valueReference="70" description="T6 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 72 --><ScalarVariable name="thruster[6].thrust" valueReference="71" description="T6 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 73 --><ScalarVariable name="thruster[6].assigned" valueReference="72" description="T6 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 74 --><ScalarVariable name="thruster[6].impulse" valueReference="73" description="T6 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 75 --><ScalarVariable name="thruster[7].available" valueReference="74" description="T7 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 76 --><ScalarVariable name="thruster[7].on" valueReference="75" description="T7 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 77 --><ScalarVariable name="thruster[7].thrust" valueReference="76" description="T7 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 78 --><ScalarVariable name="thruster[7].assigned" valueReference="77" description="T7 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 79 --><ScalarVariable name="thruster[7].impulse" valueReference="78" description="T7 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 80 --><ScalarVariable name="thruster[8].available" valueReference="79" description="T8 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 81 --><ScalarVariable name="thruster[8].on" valueReference="80" description="T8 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 82 --><ScalarVariable name="thruster[8].thrust" valueReference="81" description="T8 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 83 --><ScalarVariable name="thruster[8].assigned" valueReference="82" description="T8 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 84 --><ScalarVariable name="thruster[8].impulse" valueReference="83" description="T8 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 85 --><ScalarVariable name="thruster[9].available" valueReference="84" description="T9 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 86 --><ScalarVariable name="thruster[9].on" valueReference="85" description="T9 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 87 --><ScalarVariable name="thruster[9].thrust" valueReference="86" description="T9 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 88 --><ScalarVariable name="thruster[9].assigned" valueReference="87" description="T9 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 89 --><ScalarVariable name="thruster[9].impulse" valueReference="88" description="T9 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 90 --><ScalarVariable name="thruster[10].available" valueReference="89" description="T10 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 91 --><ScalarVariable name="thruster[10].on" valueReference="90" description="T10 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 92 --><ScalarVariable name="thruster[10].thrust" valueReference="91" description="T10 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 93 --><ScalarVariable name="thruster[10].assigned" valueReference="92" description="T10 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 94 --><ScalarVariable name="thruster[10].impulse" valueReference="93" description="T10 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 95 --><ScalarVariable name="thruster[11].available" valueReference="94" description="T11 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 96 --><ScalarVariable name="thruster[11].on" valueReference="95" description="T11 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 97 --><ScalarVariable name="thruster[11].thrust" valueReference="96" description="T11 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 98 --><ScalarVariable name="thruster[11].assigned" valueReference="97" description="T11 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 99 --><ScalarVariable name="thruster[11].impulse" valueReference="98" description="T11 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 100 --><ScalarVariable name="thruster[12].available" valueReference="99" description="T12 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 101 --><ScalarVariable name="thruster[12].on" valueReference="100" description="T12 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 102 --><ScalarVariable name="thruster[12].thrust" valueReference="101" description="T12 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 103 --><ScalarVariable name="thruster[12].assigned" valueReference="102" description="T12 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 104 --><ScalarVariable name="thruster[12].impulse" valueReference="103" description="T12 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 105 --><ScalarVariable name="thruster[13].available" valueReference="104" description="T13 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 106 --><ScalarVariable name="thruster[13].on" valueReference="105" description="T13 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 107 --><ScalarVariable name="thruster[13].thrust" valueReference="106" description="T13 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 108 --><ScalarVariable name="thruster[13].assigned" valueReference="107" description="T13 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 109 --><ScalarVariable name="thruster[13].impulse" valueReference="108" description="T13 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 110 --><ScalarVariable name="thruster[14].available" valueReference="109" description="T14 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 111 --><ScalarVariable name="thruster[14].on" valueReference="110" description="T14 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 112 --><ScalarVariable name="thruster[14].thrust" valueReference="111" description="T14 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 113 --><ScalarVariable name="thruster[14].assigned" valueReference="112" description="T14 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 114 --><ScalarVariable name="thruster[14].impulse" valueReference="113" description="T14 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 115 --><ScalarVariable name="thruster[15].available" valueReference="114" description="T15 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 116 --><ScalarVariable name="thruster[15].on" valueReference="115" description="T15 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 117 --><ScalarVariable name="thruster[15].thrust" valueReference="116" description="T15 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 118 --><ScalarVariable name="thruster[15].assigned" valueReference="117" description="T15 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 119 --><ScalarVariable name="thruster[15].impulse" valueReference="118" description="T15 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 120 --><ScalarVariable name="thruster[16].available" valueReference="119" description="T16 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 121 --><ScalarVariable name="thruster[16].on" valueReference="120" description="T16 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 122 --><ScalarVariable name="thruster[16].thrust" valueReference="121" description="T16 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 123 --><ScalarVariable name="thruster[16].assigned" valueReference="122" description="T16 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 124 --><ScalarVariable name="thruster[16].impulse" valueReference="123" description="T16 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 125 --><ScalarVariable name="thruster[17].available" valueReference="124" description="T17 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 126 --><ScalarVariable name="thruster[17].on" valueReference="125" description="T17 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 127 --><ScalarVariable name="thruster[17].thrust" valueReference="126" description="T17 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 128 --><ScalarVariable name="thruster[17].assigned" valueReference="127" description="T17 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 129 --><ScalarVariable name="thruster[17].impulse" valueReference="128" description="T17 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 130 --><ScalarVariable name="thruster[18].available" valueReference="129" description="T18 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 131 --><ScalarVariable name="thruster[18].on" valueReference="130" description="T18 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 132 --><ScalarVariable name="thruster[18].thrust" valueReference="131" description="T18 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 133 --><ScalarVariable name="thruster[18].assigned" valueReference="132" description="T18 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 134 --><ScalarVariable name="thruster[18].impulse" valueReference="133" description="T18 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 135 --><ScalarVariable name="thruster[19].available" valueReference="134" description="T19 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 136 --><ScalarVariable name="thruster[19].on" valueReference="135" description="T19 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 137 --><ScalarVariable name="thruster[19].thrust" valueReference="136" description="T19 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 138 --><ScalarVariable name="thruster[19].assigned" valueReference="137" description="T19 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 139 --><ScalarVariable name="thruster[19].impulse" valueReference="138" description="T19 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 140 --><ScalarVariable name="thruster[20].available" valueReference="139" description="T20 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 141 --><ScalarVariable name="thruster[20].on" valueReference="140" description="T20 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 142 --><ScalarVariable name="thruster[20].thrust" valueReference="141" description="T20 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 143 --><ScalarVariable name="thruster[20].assigned" valueReference="142" description="T20 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 144 --><ScalarVariable name="thruster[20].impulse" valueReference="143" description="T20 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 145 --><ScalarVariable name="thruster[21].available" valueReference="144" description="T21 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 146 --><ScalarVariable name="thruster[21].on" valueReference="145" description="T21 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 147 --><ScalarVariable name="thruster[21].thrust" valueReference="146" description="T21 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 148 --><ScalarVariable name="thruster[21].assigned" valueReference="147" description="T21 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 149 --><ScalarVariable name="thruster[21].impulse" valueReference="148" description="T21 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 150 --><ScalarVariable name="thruster[22].available" valueReference="149" description="T22 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 151 --><ScalarVariable name="thruster[22].on" valueReference="150" description="T22 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 152 --><ScalarVariable name="thruster[22].thrust" valueReference="151" description="T22 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 153 --><ScalarVariable name="thruster[22].assigned" valueReference="152" description="T22 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 154 --><ScalarVariable name="thruster[22].impulse" valueReference="153" description="T22 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 155 --><ScalarVariable name="thruster[23].available" valueReference="154" description="T23 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 156 --><ScalarVariable name="thruster[23].on" valueReference="155" description="T23 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 157 --><ScalarVariable name="thruster[23].thrust" valueReference="156" description="T23 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 158 --><ScalarVariable name="thruster[23].assigned" valueReference="157" description="T23 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 159 --><ScalarVariable name="thruster[23].impulse" valueReference="158" description="T23 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
    <!-- 160 --><ScalarVariable name="thruster[24].available" valueReference="159" description="T24 may be used (false: out of the allocation from the next control tick)" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <!-- 161 --><ScalarVariable name="thruster[24].on" valueReference="160" description="T24 valve open just before the communication point" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <!-- 162 --><ScalarVariable name="thruster[24].thrust" valueReference="161" description="T24 thrust just before the communication point" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 163 --><ScalarVariable name="thruster[24].assigned" valueReference="162" description="T24 allocation of the current control interval after dead-zone handling" causality="output" variability="discrete" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 164 --><ScalarVariable name="thruster[24].impulse" valueReference="163" description="T24 cumulative impulse" causality="output" variability="continuous" initial="calculated"><Real unit="N.s"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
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
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="121" dependencies=""/>
      <Unknown index="122" dependencies=""/>
      <Unknown index="123" dependencies=""/>
      <Unknown index="124" dependencies=""/>
      <Unknown index="126" dependencies=""/>
      <Unknown index="127" dependencies=""/>
      <Unknown index="128" dependencies=""/>
      <Unknown index="129" dependencies=""/>
      <Unknown index="131" dependencies=""/>
      <Unknown index="132" dependencies=""/>
      <Unknown index="133" dependencies=""/>
      <Unknown index="134" dependencies=""/>
      <Unknown index="136" dependencies=""/>
      <Unknown index="137" dependencies=""/>
      <Unknown index="138" dependencies=""/>
      <Unknown index="139" dependencies=""/>
      <Unknown index="141" dependencies=""/>
      <Unknown index="142" dependencies=""/>
      <Unknown index="143" dependencies=""/>
      <Unknown index="144" dependencies=""/>
      <Unknown index="146" dependencies=""/>
      <Unknown index="147" dependencies=""/>
      <Unknown index="148" dependencies=""/>
      <Unknown index="149" dependencies=""/>
      <Unknown index="151" dependencies=""/>
      <Unknown index="152" dependencies=""/>
      <Unknown index="153" dependencies=""/>
      <Unknown index="154" dependencies=""/>
      <Unknown index="156" dependencies=""/>
      <Unknown index="157" dependencies=""/>
      <Unknown index="158" dependencies=""/>
      <Unknown index="159" dependencies=""/>
      <Unknown index="161" dependencies=""/>
      <Unknown index="162" dependencies=""/>
      <Unknown index="163" dependencies=""/>
      <Unknown index="164" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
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
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="121" dependencies=""/>
      <Unknown index="122" dependencies=""/>
      <Unknown index="123" dependencies=""/>
      <Unknown index="124" dependencies=""/>
      <Unknown index="126" dependencies=""/>
      <Unknown index="127" dependencies=""/>
      <Unknown index="128" dependencies=""/>
      <Unknown index="129" dependencies=""/>
      <Unknown index="131" dependencies=""/>
      <Unknown index="132" dependencies=""/>
      <Unknown index="133" dependencies=""/>
      <Unknown index="134" dependencies=""/>
      <Unknown index="136" dependencies=""/>
      <Unknown index="137" dependencies=""/>
      <Unknown index="138" dependencies=""/>
      <Unknown index="139" dependencies=""/>
      <Unknown index="141" dependencies=""/>
      <Unknown index="142" dependencies=""/>
      <Unknown index="143" dependencies=""/>
      <Unknown index="144" dependencies=""/>
      <Unknown index="146" dependencies=""/>
      <Unknown index="147" dependencies=""/>
      <Unknown index="148" dependencies=""/>
      <Unknown index="149" dependencies=""/>
      <Unknown index="151" dependencies=""/>
      <Unknown index="152" dependencies=""/>
      <Unknown index="153" dependencies=""/>
      <Unknown index="154" dependencies=""/>
      <Unknown index="156" dependencies=""/>
      <Unknown index="157" dependencies=""/>
      <Unknown index="158" dependencies=""/>
      <Unknown index="159" dependencies=""/>
      <Unknown index="161" dependencies=""/>
      <Unknown index="162" dependencies=""/>
      <Unknown index="163" dependencies=""/>
      <Unknown index="164" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
