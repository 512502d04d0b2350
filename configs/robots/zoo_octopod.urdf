<?xml version="1.0"?>
<!-- zoo_1_4: 8 legs, 22.8 kg, legs 0.349 m, spread. Written by tools/make_zoo_robots.py. -->
<robot name="zoo_1_4">
  <link name="trunk">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="13.8122235526"/>
      <inertia ixx="0.0977623621039" ixy="0" ixz="0" iyy="0.457836472438" iyz="0" izz="0.533372302542"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.62298570364 0.274372665197 0.0982606603266"/></geometry>
    </collision>
  </link>
  <link name="imu_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="1e-06" ixz="1e-06" iyy="1e-06" iyz="1e-06" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="imu_fixed" type="fixed">
    <parent link="trunk"/>
    <child link="imu_link"/>
    <origin xyz="0 0 0.029478198098" rpy="0 0 0"/>
  </joint>
  <link name="camera_link">
    <inertial>
      <origin xyz="0.01 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="1.2e-05" ixy="0" ixz="0" iyy="2e-06" iyz="0" izz="2e-06"/>
    </inertial>
  </link>
  <joint name="camera_fixed" type="fixed">
    <parent link="trunk"/>
    <child link="camera_link"/>
    <origin xyz="0.31149285182 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l0_hip_link">
    <inertial>
      <origin xyz="-0.0316648761948 0.0175099015769 -0.0158446514073"/>
      <mass value="0.280586758157"/>
      <inertia ixx="7.37463810297e-05" ixy="4.71864377333e-05" ixz="-4.26988497766e-05" iyy="0.000132985309438" iyz="2.36114189247e-05" izz="0.000137712360615"/>
    </inertial>
    <visual>
      <origin xyz="-0.0316648761948 0.0175099015769 -0.0158446514073" rpy="3.14159265359 1.15805474715 -0.505124813336"/>
      <geometry><cylinder radius="0.0136885170026" length="0.0790016206387"/></geometry>
    </visual>
  </link>
  <joint name="l0_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="l0_hip_link"/>
    <origin xyz="0.243457902042 0.137186332598 -0.00270539336569" rpy="-2.20944430636 0.144682189769 -2.19728706606"/>
    <axis xyz="-0.144177947318 -0.794513541245 -0.589882151184"/>
    <limit lower="-0.8" upper="0.8" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="l0_thigh_link">
    <inertial>
      <origin xyz="-0.0579016511131 -0.043935974513 0.0290369330641"/>
      <mass value="0.505056164683"/>
      <inertia ixx="0.000503533057154" ixy="-0.0004184571302" ixz="0.000276554960131" iyy="0.000737476031138" iyz="0.000209850866879" izz="0.000916314004535"/>
    </inertial>
    <visual>
      <origin xyz="-0.0579016511131 -0.043935974513 0.0290369330641" rpy="0 1.19072514854 -2.49248108302"/>
      <geometry><cylinder radius="0.0136885170026" length="0.156538998844"/></geometry>
    </visual>
  </link>
  <joint name="l0_thigh_joint" type="revolute">
    <parent link="l0_hip_link"/>
    <child link="l0_thigh_link"/>
    <origin xyz="-0.0633297523896 0.0350198031538 -0.0316893028145" rpy="-2.78274468738 -0.359896869307 0.292932592062"/>
    <axis xyz="-0.385233821879 -0.0986994511555 -0.917525651316"/>
    <limit lower="-1.4" upper="1.5" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="l0_knee_link">
    <inertial>
      <origin xyz="0.0891536510317 -0.021757405994 0.0294060727002"/>
      <mass value="0.336704109789"/>
      <inertia ixx="0.000179453825366" ixy="0.000214412956968" ixz="-0.000289788359982" iyy="0.00100571114954" iyz="7.07210857603e-05" izz="0.000962454728947"/>
    </inertial>
    <visual>
      <origin xyz="0.0891536510317 -0.021757405994 0.0294060727002" rpy="0 1.26070171846 -0.239365127537"/>
      <geometry><cylinder radius="0.0136885170026" length="0.192732719791"/></geometry>
    </visual>
  </link>
  <joint name="l0_knee_joint" type="revolute">
    <parent link="l0_thigh_link"/>
    <child link="l0_knee_link"/>
    <origin xyz="-0.115803302226 -0.0878719490261 0.0580738661281" rpy="1.91785055026 -0.718457985062 -2.26419161921"/>
    <axis xyz="-0.361430904207 -0.769628101365 0.526346166581"/>
    <limit lower="-2.6" upper="-0.3" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="l0_foot">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.0324563260408"/></geometry>
    </collision>
  </link>
  <joint name="l0_foot_fixed" type="fixed">
    <parent link="l0_knee_link"/>
    <child link="l0_foot"/>
    <origin xyz="0.178307302063 -0.043514811988 0.0588121454004" rpy="-0.585609857072 -0.310094608334 -0.239365127537"/>
  </joint>
  <link name="l1_hip_link">
    <inertial>
      <origin xyz="-0.00722148380091 0.0130163503768 -0.0365887798439"/>
      <mass value="0.280586758157"/>
      <inertia ixx="0.000154640037234" ixy="7.99965697451e-06" ixz="-2.24869244753e-05" iyy="0.000144659287473" iyz="4.0531516228e-05" izz="4.51447263755e-05"/>
    </inertial>
    <visual>
      <origin xyz="-0.00722148380091 0.0130163503768 -0.0365887798439" rpy="2.79440440294 -0.173107244018 -3.07934748399"/>
      <geometry><cylinder radius="0.0136885170026" length="0.0790016206387"/></geometry>
    </visual>
  </link>
  <joint name="l1_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="l1_hip_link"/>
    <origin xyz="0.0811526340139 0.137186332598 -0.00270539336569" rpy="-1.54033729507 1.09817342685 -2.92832704864"/>
    <axis xyz="-0.890377347329 -0.455012068331 0.0138635145944"/>
    <limit lower="-0.8" upper="0.8" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="l1_thigh_link">
    <inertial>
      <origin xyz="0.0172098131945 -0.00627415652528 -0.0760958069114"/>
      <mass value="0.505056164683"/>
      <inertia ixx="0.00100628446473" ixy="1.77611575176e-05" ixz="0.000215415348268" iyy="0.00104852759953" iyz="-7.85336597035e-05" izz="0.000102511028568"/>
    </inertial>
    <visual>
      <origin xyz="0.0172098131945 -0.00627415652528 -0.0760958069114" rpy="-3.05727387367 0.220928171586 -3.12307363355"/>
      <geometry><cylinder radius="0.0136885170026" length="0.156538998844"/></geometry>
    </visual>
  </link>
  <joint name="l1_thigh_joint" type="revolute">
    <parent link="l1_hip_link"/>
    <child link="l1_thigh_link"/>
    <origin xyz="-0.0144429676018 0.0260327007536 -0.0731775596878" rpy="0.472572920925 0.168837458534 0.680298873613"/>
    <axis xyz="0.13021316746 0.990111662269 -0.0521864662497"/>
    <limit lower="-1.4" upper="1.5" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="l1_knee_link">
    <inertial>
      <origin xyz="-0.0216108040011 -0.0647044529428 0.0680645446567"/>
      <mass value="0.336704109789"/>
      <inertia ixx="0.00100641392429" ixy="-0.000154564542072" ixz="0.000162591053594" iyy="0.000595258887981" iyz="0.000486810447943" izz="0.000545946891584"/>
    </inertial>
    <visual>
      <origin xyz="-0.0216108040011 -0.0647044529428 0.0680645446567" rpy="0 0.78652404043 -1.89314004166"/>
      <geometry><cylinder radius="0.0136885170026" length="0.192732719791"/></geometry>
    </visual>
  </link>
  <joint name="l1_knee_joint" type="revolute">
    <parent link="l1_thigh_link"/>
    <child link="l1_knee_link"/>
    <origin xyz="0.0344196263891 -0.0125483130506 -0.152191613823" rpy="2.14116489459 -0.264592782072 1.0880157489"/>
    <axis xyz="0.891129962217 -0.434650332443 -0.130255437303"/>
    <limit lower="-2.6" upper="-0.3" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="l1_foot">
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.0324563260408"/></geometry>
    </collision>
  </link>
  <joint name="l1_foot_fixed" type="fixed">
    <parent link="l1_knee_link"/>
    <child link="l1_foot"/>
    <origin xyz="-0.0432216080022 -0.129408905886 0.136129089313" rpy="2.95653626554 -0.784272286365 -1.89314004166"/>
  </joint>
  <link name="l2_hip_link">
    <inertial>
      <origin xyz="-0.0245804901381 -0.0134815909954 -0.0278273287379"/>
      <mass value="0.280586758157"/>
      <inertia ixx="0.000107657698472" ixy="-2.82024851249e-05" ixz="-5.82127009389e-05" iyy="0.000143610118467" iyz="-3.19277532867e-05" izz="9.31762341435e-05"/>
    </inertial>
    <visual>
      <origin xyz="-0.0245804901381 -0.0134815909954 -0.0278273287379" rpy="3.14159265359 0.789113336456 0.501665585265"/>
      <geometry><cylinder radius="0.0136885170026" length="0.0790016206387"/></geometry>
    </visual>
  </link>
  <joint name="l2_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="l2_hip_link"/>
    <origin xyz="-0.0811526340139 0.137186332598 -0.00270539336569" rpy="1.81613582753 0.25162612045 -0.497771402346"/>
    <axis xyz="-0.248979199763 0.93950675874 -0.23523691965"/>
    <limit lower="-0.8" upper="0.8" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="l2_thigh_link">
    <inertial>
      <origin xyz="0.0110766346576 -0.0679283297212 0.037271500181"/>
      <mass value="0.505056164683"/>
      <inertia ixx="0.00103482116678" ixy="0.000123765194304" ixz="-6.79085512753e-05" iyy="0.000296003009686" iyz="0.000416454510284" izz="0.000826498916361"/>
    </inertial>
    <visual>
      <origin xyz="0.0110766346576 -0.0679283297212 0.037271500181" rpy="0 1.07447446082 -1.40915541872"/>
      <geometry><cylinder radius="0.0136885170026" length="0.156538998844"/></geometry>
    </visual>
  </link>
  <joint name="l2_thigh_joint" type="revolute">
    <parent link="l2_hip_link"/>
    <child link="l2_thigh_link"/>
    <origin xyz="-0.0491609802762 -0.0269631819908 -0.0556546574758" rpy="1.75751956238 -0.588227569204 -2.19290318931"/>
    <axis xyz="-0.750970358516 -0.407539244159 -0.519572213557"/>
    <limit lower="-1.4" upper="1.5" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="l2_knee_link">
    <inertial>
      <origin xyz="0.023275615538 0.0694342847547 -0.0626386553293"/>
      <mass value="0.336704109789"/>
      <inertia ixx="0.000998153833541" ixy="-0.000178640497054" ixz="0.000161156704679" iyy="0.000525128750488" iyz="0.000480752077406" izz="0.000624337119821"/>
    </inertial>
    <visual>
      <origin xyz="0.023275615538 0.0694342847547 -0.0626386553293" rpy="3.14159265359 0.863204770258 -1.89424203655"/>
      <geometry><cylinder radius="0.0136885170026" length="0.192732719791"/></geometry>
    </visual>
  </link>
  <joint name="l2_knee_joint" type="revolute">
    <parent link="l2_thigh_link"/>
    <child link="l2_knee_link"/>
    <origin xyz="0.0221532693152 -0.135856659442 0.074543000362" rpy="-3.13534578197 0.449956604817 -0.440731786553"/>
    <axis xyz="-0.229075316296 0.693241889626 0.683330214415"/>
    <limit lower="-2.6" upper="-0.3" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="l2_foot">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.0324563260408"/></geometry>
    </collision>
  </link>
  <joint name="l2_foot_fixed" type="fixed">
    <parent link="l2_knee_link"/>
    <child link="l2_foot"/>
    <origin xyz="0.046551231076 0.138868569509 -0.125277310659" rpy="-2.02365038071 0.707591556537 1.24735061704"/>
  </joint>
  <link name="l3_hip_link">
    <inertial>
      <origin xyz="-0.0211685777022 -0.00682493165333 -0.0326439219745"/>
      <mass value="0.280586758157"/>
      <inertia ixx="0.000120941911129" ixy="-1.22954854063e-05" ixz="-5.88098001019e-05" iyy="0.00015511408435" iyz="-1.89607857404e-05" izz="6.83880556037e-05"/>
    </inertial>
    <visual>
      <origin xyz="-0.0211685777022 -0.00682493165333 -0.0326439219745" rpy="3.14159265359 0.59809199773 0.311886290467"/>
      <geometry><cylinder radius="0.0136885170026" length="0.0790016206387"/></geometry>
    </visual>
  </link>
  <joint name="l3_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="l3_hip_link"/>
    <origin xyz="-0.243457902042 0.137186332598 -0.00270539336569" rpy="1.1276458166 0.761073281736 -0.233216536538"/>
    <axis xyz="-0.689699001417 0.654152295509 0.310483593326"/>
    <limit lower="-0.8" upper="0.8" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="l3_thigh_link">
    <inertial>
      <origin xyz="0.0719452528717 0.00644655040793 0.0301402905901"/>
      <mass value="0.505056164683"/>
      <inertia ixx="0.000203582367414" ixy="-7.62902936979e-05" ixz="-0.000356688690192" iyy="0.00104816687734" iyz="-3.19605745964e-05" izz="0.000905573848071"/>
    </inertial>
    <visual>
      <origin xyz="0.0719452528717 0.00644655040793 0.0301402905901" rpy="0 1.17549805881 0.0893649004902"/>
      <geometry><cylinder radius="0.0136885170026" length="0.156538998844"/></geometry>
    </visual>
  </link>
  <joint name="l3_thigh_joint" type="revolute">
    <parent link="l3_hip_link"/>
    <child link="l3_thigh_link"/>
    <origin xyz="-0.0423371554044 -0.0136498633067 -0.065287843949" rpy="2.75703948177 0.670053959038 -2.42673157017"/>
    <axis xyz="-0.374847259669 -0.116661195971 0.919717183309"/>
    <limit lower="-1.4" upper="1.5" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="l3_knee_link">
    <inertial>
      <origin xyz="-0.00736407429444 0.0377291222715 0.088367183173"/>
      <mass value="0.336704109789"/>
      <inertia ixx="0.00105204299065" ixy="3.07114018421e-05" ixz="7.19306442528e-05" iyy="0.000900690430466" iyz="-0.000368529697497" izz="0.000194886282736"/>
    </inertial>
    <visual>
      <origin xyz="-0.00736407429444 0.0377291222715 0.088367183173" rpy="0.404586953117 0.0703377066409 -3.11150720796"/>
      <geometry><cylinder radius="0.0136885170026" length="0.192732719791"/></geometry>
    </visual>
  </link>
  <joint name="l3_knee_joint" type="revolute">
    <parent link="l3_thigh_link"/>
    <child link="l3_knee_link"/>
    <origin xyz="0.143890505743 0.0128931008159 0.0602805811803" rpy="-0.677056756598 -0.465863123333 -1.78871170029"/>
    <axis xyz="0.587299574814 -0.725535599561 0.358716187525"/>
    <limit lower="-2.6" upper="-0.3" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="l3_foot">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.0324563260408"/></geometry>
    </collision>
  </link>
  <joint name="l3_foot_fixed" type="fixed">
    <parent link="l3_knee_link"/>
    <child link="l3_foot"/>
    <origin xyz="-0.0147281485889 0.0754582445429 0.176734366346" rpy="-1.11805410707 -1.16047332032 1.7635556653"/>
  </joint>
  <link name="r0_hip_link">
    <inertial>
      <origin xyz="0.0127309862589 0.0258150820107 0.0270521264514"/>
      <mass value="0.280586758157"/>
      <inertia ixx="0.000145284585945" ixy="-2.79699217518e-05" ixz="-2.93102249201e-05" iyy="0.000102362631142" iyz="-5.94334048185e-05" izz="9.67968339951e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.0127309862589 0.0258150820107 0.0270521264514" rpy="0 0.816398619843 1.1126350391"/>
      <geometry><cylinder radius="0.0136885170026" length="0.0790016206387"/></geometry>
    </visual>
  </link>
  <joint name="r0_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="r0_hip_link"/>
    <origin xyz="0.243457902042 -0.137186332598 -0.00270539336569" rpy="2.10540529534 0.584871586952 -0.396885300309"/>
    <axis xyz="-0.552092318267 0.717443520104 -0.424816275078"/>
    <limit lower="-0.8" upper="0.8" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="r0_thigh_link">
    <inertial>
      <origin xyz="-0.0695025170008 -0.0141765011811 0.0330838553468"/>
      <mass value="0.505056164683"/>
      <inertia ixx="0.000260416910781" ixy="-0.000162072507583" ixz="0.000378230377728" iyy="0.00102194465975" iyz="7.71480462574e-05" izz="0.000874961522299"/>
    </inertial>
    <visual>
      <origin xyz="-0.0695025170008 -0.0141765011811 0.0330838553468" rpy="0 1.13438315723 -2.94038171124"/>
      <geometry><cylinder radius="0.0136885170026" length="0.156538998844"/></geometry>
    </visual>
  </link>
  <joint name="r0_thigh_joint" type="revolute">
    <parent link="r0_hip_link"/>
    <child link="r0_thigh_link"/>
    <origin xyz="0.0254619725178 0.0516301640214 0.0541042529027" rpy="-1.1369373991 0.435700570272 -1.59348228824"/>
    <axis xyz="-0.0154597822103 -0.906890619034 -0.421082415025"/>
    <limit lower="-1.4" upper="1.5" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="r0_knee_link">
    <inertial>
      <origin xyz="0.00215998974807 0.0896424933071 0.0352991948561"/>
      <mass value="0.336704109789"/>
      <inertia ixx="0.00105752161379" ixy="-2.14027902128e-05" ixz="-8.42793673307e-06" iyy="0.00016979261178" iyz="-0.000349770762968" izz="0.000920305478278"/>
    </inertial>
    <visual>
      <origin xyz="0.00215998974807 0.0896424933071 0.0352991948561" rpy="0 1.19576460462 1.54670538749"/>
      <geometry><cylinder radius="0.0136885170026" length="0.192732719791"/></geometry>
    </visual>
  </link>
  <joint name="r0_knee_joint" type="revolute">
    <parent link="r0_thigh_link"/>
    <child link="r0_knee_link"/>
    <origin xyz="-0.139005034002 -0.0283530023622 0.0661677106936" rpy="0.414864067565 -0.965205855123 1.09021687675"/>
    <axis xyz="-0.808036866205 -0.198896005857 0.554541974703"/>
    <limit lower="-2.6" upper="-0.3" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="r0_foot">
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.0324563260408"/></geometry>
    </collision>
  </link>
  <joint name="r0_foot_fixed" type="fixed">
    <parent link="r0_knee_link"/>
    <child link="r0_foot"/>
    <origin xyz="0.00431997949615 0.179284986614 0.0705983897123" rpy="-2.5031272514 -0.375031722179 1.54670538749"/>
  </joint>
  <link name="r1_hip_link">
    <inertial>
      <origin xyz="0.0094620051809 0.0318667667911 0.0213376111157"/>
      <mass value="0.280586758157"/>
      <inertia ixx="0.000151458832176" ixy="-2.56611949791e-05" ixz="-1.71824334366e-05" iyy="7.26547851937e-05" iyz="-5.78681356394e-05" izz="0.000120330433713"/>
    </inertial>
    <visual>
      <origin xyz="0.0094620051809 0.0318667667911 0.0213376111157" rpy="0 1.00014343376 1.28216401165"/>
      <geometry><cylinder radius="0.0136885170026" length="0.0790016206387"/></geometry>
    </visual>
  </link>
  <joint name="r1_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="r1_hip_link"/>
    <origin xyz="0.0811526340139 -0.137186332598 -0.00270539336569" rpy="2.75073240207 -0.675902003879 -0.312087186747"/>
    <axis xyz="0.625601263119 0.297221935166 -0.721305885766"/>
    <limit lower="-0.8" upper="0.8" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="r1_thigh_link">
    <inertial>
      <origin xyz="0.0586994241697 0.00883131813818 -0.0510147033892"/>
      <mass value="0.505056164683"/>
      <inertia ixx="0.000488231991429" ixy="-8.52705632015e-05" ixz="0.000492571145269" iyy="0.00104217381748" iyz="7.41072429771e-05" izz="0.00062691728392"/>
    </inertial>
    <visual>
      <origin xyz="0.0586994241697 0.00883131813818 -0.0510147033892" rpy="3.14159265359 0.860863706985 -2.99226280765"/>
      <geometry><cylinder radius="0.0136885170026" length="0.156538998844"/></geometry>
    </visual>
  </link>
  <joint name="r1_thigh_joint" type="revolute">
    <parent link="r1_hip_link"/>
    <child link="r1_thigh_link"/>
    <origin xyz="0.0189240103618 0.0637335335821 0.0426752222314" rpy="-2.29778711531 -0.27620498441 2.01341715176"/>
    <axis xyz="0.631740869131 0.16993770884 0.756323111761"/>
    <limit lower="-1.4" upper="1.5" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="r1_knee_link">
    <inertial>
      <origin xyz="-0.0821360247186 0.00831463121757 -0.0497093117098"/>
      <mass value="0.336704109789"/>
      <inertia ixx="0.000312323601401" ixy="7.54886134619e-05" ixz="-0.000451311299193" iyy="0.00105039561323" iyz="4.56862507039e-05" izz="0.000784900489224"/>
    </inertial>
    <visual>
      <origin xyz="-0.0821360247186 0.00831463121757 -0.0497093117098" rpy="3.14159265359 1.02881221459 -0.100886342678"/>
      <geometry><cylinder radius="0.0136885170026" length="0.192732719791"/></geometry>
    </visual>
  </link>
  <joint name="r1_knee_joint" type="revolute">
    <parent link="r1_thigh_link"/>
    <child link="r1_knee_link"/>
    <origin xyz="0.117398848339 0.0176626362764 -0.102029406778" rpy="1.71044233479 -1.03354883155 -2.27449788003"/>
    <axis xyz="0.374267959289 0.789549374345 -0.486348928365"/>
    <limit lower="-2.6" upper="-0.3" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="r1_foot">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.0324563260408"/></geometry>
    </collision>
  </link>
  <joint name="r1_foot_fixed" type="fixed">
    <parent link="r1_knee_link"/>
    <child link="r1_foot"/>
    <origin xyz="-0.164272049437 0.0166292624351 -0.0994186234195" rpy="0.603720333388 0.541984112208 3.04070631091"/>
  </joint>
  <link name="r2_hip_link">
    <inertial>
      <origin xyz="0.0106737664502 0.0379362507964 0.00268804783459"/>
      <mass value="0.280586758157"/>
      <inertia ixx="0.000149382288657" ixy="-3.44609937158e-05" ixz="-2.44180164331e-06" iyy="3.65984434112e-05" iyz="-8.67854847373e-06" izz="0.000158463319014"/>
    </inertial>
    <visual>
      <origin xyz="0.0106737664502 0.0379362507964 0.00268804783459" rpy="0 1.50269324709 1.29652638194"/>
      <geometry><cylinder radius="0.0136885170026" length="0.0790016206387"/></geometry>
    </visual>
  </link>
  <joint name="r2_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="r2_hip_link"/>
    <origin xyz="-0.0811526340139 -0.137186332598 -0.00270539336569" rpy="-0.217881701939 -0.481399277202 -3.03179604604"/>
    <axis xyz="0.463019874833 -0.191594639689 0.865392448287"/>
    <limit lower="-0.8" upper="0.8" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="r2_thigh_link">
    <inertial>
      <origin xyz="0.0603745712942 0.0483197221804 0.0120925650401"/>
      <mass value="0.505056164683"/>
      <inertia ixx="0.000455421733604" ixy="-0.000479864087539" ixz="-0.000120091495297" iyy="0.000670952008725" iyz="-9.61131079626e-05" izz="0.0010309493505"/>
    </inertial>
    <visual>
      <origin xyz="0.0603745712942 0.0483197221804 0.0120925650401" rpy="0 1.41567590917 0.67494355834"/>
      <geometry><cylinder radius="0.0136885170026" length="0.156538998844"/></geometry>
    </visual>
  </link>
  <joint name="r2_thigh_joint" type="revolute">
    <parent link="r2_hip_link"/>
    <child link="r2_thigh_link"/>
    <origin xyz="0.0213475329005 0.0758725015928 0.00537609566918" rpy="-1.17679940786 -0.658475255287 0.906153061136"/>
    <axis xyz="-0.0179515260784 0.263785816326 -0.964414219004"/>
    <limit lower="-1.4" upper="1.5" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="r2_knee_link">
    <inertial>
      <origin xyz="0.0875485037117 0.036657061415 -0.0166731720372"/>
      <mass value="0.336704109789"/>
      <inertia ixx="0.000210805556114" ixy="-0.000354740809234" ixz="0.000161351027951" iyy="0.000909505312297" iyz="6.7558602263e-05" izz="0.00102730883544"/>
    </inertial>
    <visual>
      <origin xyz="0.0875485037117 0.036657061415 -0.0166731720372" rpy="3.14159265359 1.39690266226 -2.74506535352"/>
      <geometry><cylinder radius="0.0136885170026" length="0.192732719791"/></geometry>
    </visual>
  </link>
  <joint name="r2_knee_joint" type="revolute">
    <parent link="r2_thigh_link"/>
    <child link="r2_knee_link"/>
    <origin xyz="0.120749142588 0.0966394443608 0.0241851300803" rpy="1.21527997932 0.152960350975 0.372153479999"/>
    <axis xyz="0.225213644378 -0.794434325672 -0.564050455704"/>
    <limit lower="-2.6" upper="-0.3" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="r2_foot">
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.0324563260408"/></geometry>
    </collision>
  </link>
  <joint name="r2_foot_fixed" type="fixed">
    <parent link="r2_knee_link"/>
    <child link="r2_foot"/>
    <origin xyz="0.175097007423 0.07331412283 -0.0333463440744" rpy="0.609780346213 0.173893664534 0.396527300065"/>
  </joint>
  <link name="r3_hip_link">
    <inertial>
      <origin xyz="-0.0257640075984 0.0178959187685 -0.0240055414391"/>
      <mass value="0.280586758157"/>
      <inertia ixx="0.000102586829663" ixy="3.92394680548e-05" ixz="-5.26357259787e-05" iyy="0.000131822156021" iyz="3.65612637258e-05" izz="0.000110035065399"/>
    </inertial>
    <visual>
      <origin xyz="-0.0257640075984 0.0178959187685 -0.0240055414391" rpy="3.14159265359 0.917606415317 -0.607098861557"/>
      <geometry><cylinder radius="0.0136885170026" length="0.0790016206387"/></geometry>
    </visual>
  </link>
  <joint name="r3_hip_joint" type="revolute">
    <parent link="trunk"/>
    <child link="r3_hip_link"/>
    <origin xyz="-0.243457902042 -0.137186332598 -0.00270539336569" rpy="2.28896564658 -0.849046151463 1.73099143479"/>
    <axis xyz="0.75065053951 0.497514346563 -0.434745031596"/>
    <limit lower="-0.8" upper="0.8" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="r3_thigh_link">
    <inertial>
      <origin xyz="-0.0446937836682 -0.0292523305465 -0.0572091024123"/>
      <mass value="0.505056164683"/>
      <inertia ixx="0.000726428145434" ixy="-0.00021505391605" ixz="-0.000420583292942" iyy="0.000914248772028" iyz="-0.000275274109679" izz="0.000516646175365"/>
    </inertial>
    <visual>
      <origin xyz="-0.0446937836682 -0.0292523305465 -0.0572091024123" rpy="3.14159265359 0.751120551771 0.579536065828"/>
      <geometry><cylinder radius="0.0136885170026" length="0.156538998844"/></geometry>
    </visual>
  </link>
  <joint name="r3_thigh_joint" type="revolute">
    <parent link="r3_hip_link"/>
    <child link="r3_thigh_link"/>
    <origin xyz="-0.0515280151968 0.035791837537 -0.0480110828782" rpy="0.00771698819216 0.19715039862 -1.08903816506"/>
    <axis xyz="0.820910336294 -0.253315660203 -0.511798198572"/>
    <limit lower="-1.4" upper="1.5" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="r3_knee_link">
    <inertial>
      <origin xyz="0.00946151568058 0.0131815340432 -0.0949905374278"/>
      <mass value="0.336704109789"/>
      <inertia ixx="0.0010481420898" ixy="-1.37857832639e-05" ixz="9.93449591535e-05" iyy="0.00103883133732" iyz="0.000138404776287" izz="6.06462767286e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.00946151568058 0.0131815340432 -0.0949905374278" rpy="3.00304546665 0.097404838865 3.12803276921"/>
      <geometry><cylinder radius="0.0136885170026" length="0.192732719791"/></geometry>
    </visual>
  </link>
  <joint name="r3_knee_joint" type="revolute">
    <parent link="r3_thigh_link"/>
    <child link="r3_knee_link"/>
    <origin xyz="-0.0893875673364 -0.058504661093 -0.114418204825" rpy="-0.299260157219 0.836681528915 0.343040417979"/>
    <axis xyz="0.840801503684 -0.541274639033 0.00863692902924"/>
    <limit lower="-2.6" upper="-0.3" effort="22.2081505884" velocity="20.3910054864"/>
  </joint>
  <link name="r3_foot">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.0324563260408"/></geometry>
    </collision>
  </link>
  <joint name="r3_foot_fixed" type="fixed">
    <parent link="r3_knee_link"/>
    <child link="r3_foot"/>
    <origin xyz="0.0189230313612 0.0263630680865 -0.189981074856" rpy="-0.051318291229 1.40161534967 0.948233165026"/>
  </joint>
</robot>
