<launch>
  <!-- The node suite on a scene: map_publisher (scene -> latched octomap_binary in frame map,
       static map -> odom), planner_node (~walk_to action, ~plan_to_goal service), walking_node
       (~execute action, 200 Hz joint states, odom -> base_link), robot_state_publisher, rviz.
       roslaunch humanoid_mldof demo.launch [scenario:=FILE] [rviz:=true]
       then e.g. (scripts/demo.sh does this and prints the exact line):
       rostopic pub -1 /planner_node/walk_to/goal humanoid_mldof/WalkToActionGoal \
         "{goal: {target_pose: {header: {frame_id: map}, pose: {position: {x: 3.5, y: 1.0},
           orientation: {z: -0.7071, w: 0.7071}}}, seed: 1, time_limit: 5.0, execute: true}}" -->
  <arg name="scenario" default="$(find humanoid_mldof)/config/scenarios/paper_table1.yaml"/>
  <arg name="rviz" default="false"/>
  <arg name="rviz_config" default="$(find humanoid_mldof)/config/demo.rviz"/>
  <arg name="planner" default="multilevel-connect"/>
  <!-- where the robot stands at start (the scene's start): [m, m, rad] -->
  <arg name="start_x" default="0.0"/>
  <arg name="start_y" default="0.0"/>
  <arg name="start_theta" default="0.0"/>
  <param name="robot_description" textfile="$(find humanoid_mldof)/urdf/hrp2_class.urdf"/>
  <node pkg="humanoid_mldof" type="map_publisher" name="map_publisher" output="screen">
    <param name="map" value="$(arg scenario)"/>
  </node>
  <node pkg="humanoid_mldof" type="planner_node" name="planner_node" output="screen">
    <!-- the scene's bounds and start; the map also arrives on octomap_binary -->
    <param name="scenario" value="$(arg scenario)"/>
    <param name="planner" value="$(arg planner)"/>
  </node>
  <node pkg="humanoid_mldof" type="walking_node" name="walking_node" output="screen">
    <param name="start_x" value="$(arg start_x)"/>
    <param name="start_y" value="$(arg start_y)"/>
    <param name="start_theta" value="$(arg start_theta)"/>
  </node>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
