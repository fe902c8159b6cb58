# A multi-layer grid map, as published by elevation_mapping and grid_map.
# Wire-compatible with grid_map_msgs/GridMap of ROS 1 (same fields, same md5sum).

GridMapInfo info                         # geometry of the map
string[] layers                          # names of the layers, one per entry of data
string[] basic_layers                    # layers whose validity defines a cell's validity
std_msgs/Float32MultiArray[] data        # one array per layer; column-major, labels column_index/row_index
uint16 outer_start_index                 # circular buffer start: row index of the first stored cell
uint16 inner_start_index                 # circular buffer start: column index of the first stored cell
