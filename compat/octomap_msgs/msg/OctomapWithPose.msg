# An OctoMap octree together with the pose of its origin.
# Wire-compatible with octomap_msgs/OctomapWithPose of ROS 1 (same fields, same md5sum).

Header header                 # stamp of the data; frame_id of the frame the origin is given in
geometry_msgs/Pose origin     # pose of the octree's origin in header.frame_id
octomap_msgs/Octomap octomap  # the tree itself
