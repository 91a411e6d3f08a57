<?xml version="1.0"?>
<!-- b21r: written by arplace from its DH robot file (io::robotToUrdf) -->
<robot name="b21r">
  <link name="base_link">
    <collision>
      <origin xyz="0 0 0.7" rpy="0 0 0"/>
      <geometry><cylinder radius="0.25" length="1.4"/></geometry>
    </collision>
  </link>
  <link name="right_link1"/>
  <joint name="right_joint1" type="revolute">
    <parent link="base_link"/>
    <child link="right_link1"/>
    <origin xyz="0.27 0.107 1" rpy="1.5707963267948963 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898038469" upper="4.71238898038469" effort="10" velocity="1"/>
  </joint>
  <link name="right_link2"/>
  <joint name="right_joint2" type="revolute">
    <parent link="right_link1"/>
    <child link="right_link2"/>
    <origin xyz="0 0 0.227" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898038469" upper="4.71238898038469" effort="10" velocity="1"/>
  </joint>
  <link name="right_link3"/>
  <joint name="right_joint3" type="revolute">
    <parent link="right_link2"/>
    <child link="right_link3"/>
    <origin xyz="0 0 0.261" rpy="-1.5707963267948968 -3.141592653589793 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="10" velocity="1"/>
  </joint>
  <link name="right_link4"/>
  <joint name="right_joint4" type="revolute">
    <parent link="right_link3"/>
    <child link="right_link4"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898038469" upper="4.71238898038469" effort="10" velocity="1"/>
  </joint>
  <link name="right_link5"/>
  <joint name="right_joint5" type="revolute">
    <parent link="right_link4"/>
    <child link="right_link5"/>
    <origin xyz="0 0 0.31" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="10" velocity="1"/>
  </joint>
  <link name="right_link6"/>
  <joint name="right_joint6" type="revolute">
    <parent link="right_link5"/>
    <child link="right_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898038469" upper="4.71238898038469" effort="10" velocity="1"/>
  </joint>
  <link name="right_tool"/>
  <joint name="right_tool_joint" type="fixed">
    <parent link="right_link6"/>
    <child link="right_tool"/>
    <origin xyz="0 0 0.272" rpy="0 0 0"/>
  </joint>
  <link name="left_link1"/>
  <joint name="left_joint1" type="revolute">
    <parent link="base_link"/>
    <child link="left_link1"/>
    <origin xyz="0.27 -0.107 1" rpy="1.5707963267948963 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898038469" upper="4.71238898038469" effort="10" velocity="1"/>
  </joint>
  <link name="left_link2"/>
  <joint name="left_joint2" type="revolute">
    <parent link="left_link1"/>
    <child link="left_link2"/>
    <origin xyz="0 0 -0.227" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898038469" upper="4.71238898038469" effort="10" velocity="1"/>
  </joint>
  <link name="left_link3"/>
  <joint name="left_joint3" type="revolute">
    <parent link="left_link2"/>
    <child link="left_link3"/>
    <origin xyz="0 0 -0.261" rpy="-1.5707963267948968 -3.141592653589793 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="10" velocity="1"/>
  </joint>
  <link name="left_link4"/>
  <joint name="left_joint4" type="revolute">
    <parent link="left_link3"/>
    <child link="left_link4"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898038469" upper="4.71238898038469" effort="10" velocity="1"/>
  </joint>
  <link name="left_link5"/>
  <joint name="left_joint5" type="revolute">
    <parent link="left_link4"/>
    <child link="left_link5"/>
    <origin xyz="0 0 -0.31" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="10" velocity="1"/>
  </joint>
  <link name="left_link6"/>
  <joint name="left_joint6" type="revolute">
    <parent link="left_link5"/>
    <child link="left_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.71238898038469" upper="4.71238898038469" effort="10" velocity="1"/>
  </joint>
  <link name="left_tool"/>
  <joint name="left_tool_joint" type="fixed">
    <parent link="left_link6"/>
    <child link="left_tool"/>
    <origin xyz="0 -9.797174393178826e-18 -0.272" rpy="3.141592653589793 0 0"/>
  </joint>
</robot>
