# Geometry of a grid map: where it lies and how large it is.
# Wire-compatible with grid_map_msgs/GridMapInfo of ROS 1 (same fields, same md5sum).

Header header               # stamp of the data; frame_id of the map frame
float64 resolution          # [m] side of one square cell
float64 length_x            # [m] extent of the map along x of the map frame
float64 length_y            # [m] extent of the map along y of the map frame
geometry_msgs/Pose pose     # position of the grid centre in the map frame (orientation is not used)
