<launch>
  <!-- The node suite: planner_node (OctoMap + goal service -> walk plan), walking_node (walk plan
       -> 200 Hz joint states), robot_state_publisher, rviz.
       roslaunch humanoid_mldof planner.launch [scenario:=FILE] [rviz:=true]
       rosservice call /planner_node/plan_to_goal "{goal: {x: 3.5, y: 1.0, theta: -1.5708}, seed: 1}" -->
  <arg name="scenario" default="$(find humanoid_mldof)/config/scenarios/paper_table1.yaml"/>
  <arg name="rviz" default="false"/>
  <arg name="planner" default="multilevel-connect"/>
  <param name="robot_description" textfile="$(find humanoid_mldof)/urdf/hrp2_class.urdf"/>
  <node pkg="humanoid_mldof" type="planner_node" name="planner_node" output="screen">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="planner" value="$(arg planner)"/>
  </node>
  <node pkg="humanoid_mldof" type="walking_node" name="walking_node" output="screen"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find humanoid_mldof)/config/planner.rviz"/>
</launch>
