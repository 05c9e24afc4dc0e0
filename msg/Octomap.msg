# Field-for-field copy of octomap_msgs/Octomap (same wire format and MD5 sum), since
# octomap_msgs is not packaged in Debian.
Header header
# true: binary occupancy (.bt stream); false: full probabilities (.ot stream)
bool binary
# class id of the octree; this package accepts "OcTree"
string id
float64 resolution
int8[] data
