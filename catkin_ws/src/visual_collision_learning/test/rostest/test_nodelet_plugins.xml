<library path="lib/libvisual_collision_learning_test_nodelets">
  <class name="visual_collision_learning/ZeroCopyProbe"
         type="visual_collision_learning::ZeroCopyProbeNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Test only: reports the address of each left image it receives.</description>
  </class>
</library>
