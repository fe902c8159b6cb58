# A serialized OctoMap octree, as published by octomap_server.
# Wire-compatible with octomap_msgs/Octomap of ROS 1 (same fields, same md5sum).

Header header          # stamp of the data; frame_id of the map frame
bool binary            # true: binary stream (occupancy as two bits per node); false: full stream
string id              # class id of the tree, e.g. "OcTree" or "ColorOcTree"
float64 resolution     # [m] side of the finest voxel
int8[] data            # the serialized tree
