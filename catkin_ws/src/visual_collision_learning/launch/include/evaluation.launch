<launch>
  <!-- The evaluator (the only reader of ground_truth/*) and the report node, which waits for metrics.json, writes
       report.md and figures/ and then ends the launch (required). -->
  <arg name="results_dir"/>
  <arg name="scene" default="$(find visual_collision_learning)/config/scenes/default.yaml"/>
  <arg name="body" default="tracked"/>
  <arg name="noise" default=""/>
  <arg name="compare" default=""/>
  <arg name="manager" default="vcl_manager"/>
  <arg name="distributed" default="false"/>

  <arg name="how" value="$(eval 'standalone' if distributed else 'load')"/>
  <arg name="into" value="$(eval '' if distributed else manager + ' --no-bond')"/>

  <node pkg="nodelet" type="nodelet" name="evaluator"
        args="$(arg how) visual_collision_learning/Evaluator $(arg into)" output="screen">
    <param name="body_source" value="$(arg body)"/>
    <param name="results_dir" value="$(arg results_dir)"/>
    <rosparam command="load" file="$(arg scene)" ns="scene"/>
    <param if="$(eval noise != '')" name="scene/simulation/pixel_noise_stddev" value="$(arg noise)"/>
  </node>
  <node pkg="visual_collision_learning" type="make_report.py" name="report" output="screen" required="true">
    <param name="results_dir" value="$(arg results_dir)"/>
    <param name="compare_results_dirs" value="$(arg compare)"/>
  </node>
</launch>
