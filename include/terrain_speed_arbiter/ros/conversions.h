// Core results to the node's messages (doc/design.md, Layout: ros/conversions.h, msg <-> core).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include "terrain_speed_arbiter/core/terrain/height_grid.h"

#include "terrain_speed_arbiter/RoadAssessment.h"
#include "terrain_speed_arbiter/SpeedLimits.h"
#include "terrain_speed_arbiter/core/decision/operation_modes.h"
#include "terrain_speed_arbiter/core/decision/speed_decision.h"

namespace tsa {

/// The road fields of the message.
void FillRoadAssessment(const RoadAssessment& road, terrain_speed_arbiter::RoadAssessment* msg);

/// Every mode's limit, the road and the active mode's speed profile (header, commanded speed, status and
/// reason are the caller's).
void FillSpeedLimits(const SpeedDecisions& decisions, const std::string& active_mode, terrain_speed_arbiter::SpeedLimits* msg);

/// Every mode at the fallback speed with source SOURCE_FALLBACK (no decision stands).
void FillFallbackLimits(const std::vector<OperationMode>& modes, double fallback_speed_mps,
                        terrain_speed_arbiter::SpeedLimits* msg);

/// The wheel tracks as line strips coloured by the active mode's speed profile (red slow, green at the
/// cap), and a text of the active limit above the vehicle. Points in `frame_id`; heights NaN are drawn at 0;
/// track_s_m: each point's arc length from the vehicle's position, as the limits' profile_s.
visualization_msgs::MarkerArray MakeMarkers(const terrain_speed_arbiter::SpeedLimits& limits,
                                            const std::vector<Eigen::Vector3d>& left_track,
                                            const std::vector<Eigen::Vector3d>& right_track,
                                            const std::vector<double>& track_s_m, const std::string& frame_id,
                                            const ros::Time& stamp);

/// The map the decision read, for RViz: one CUBE_LIST marker (namespace "map") of its known cells, coloured
/// by height from blue (lowest) to red (highest), every `stride`-th cell along each axis so that at most
/// `max_cells` are drawn (each drawn as large as the cells it stands for). DELETE for an empty grid.
visualization_msgs::Marker MakeTerrainMarker(const HeightGrid& grid, const ros::Time& stamp, std::size_t max_cells = 20000);

}  // namespace tsa
