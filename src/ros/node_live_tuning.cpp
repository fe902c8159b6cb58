// The node's live tuning (dynamic_reconfigure): see SpeedArbiterNode::StartLiveTuning in node.h and
// doc/node.md, Live tuning.
#include "terrain_speed_arbiter/ros/node.h"


namespace tsa {
namespace {

LiveSettings SettingsOf(const terrain_speed_arbiter::SpeedArbiterConfig& config) {
  LiveSettings settings;
  settings.active_mode = config.active_mode;
  settings.mode_limits = config.mode_limits;
  settings.preview_length_m = config.preview_length;
  settings.verification = config.verification;
  settings.time_budget_s = config.time_budget;
  settings.fallback_speed_mps = config.fallback_speed;
  settings.unknown_terrain_speed_mps = config.unknown_terrain_speed;
  settings.hold_time_s = config.hold_time;
  settings.rise_rate_mps2 = config.rise_rate;
  return settings;
}

void Fill(const LiveSettings& settings, terrain_speed_arbiter::SpeedArbiterConfig* config) {
  config->active_mode = settings.active_mode;
  config->mode_limits = settings.mode_limits;
  config->preview_length = settings.preview_length_m;
  config->verification = settings.verification;
  config->time_budget = settings.time_budget_s;
  config->fallback_speed = settings.fallback_speed_mps;
  config->unknown_terrain_speed = settings.unknown_terrain_speed_mps;
  config->hold_time = settings.hold_time_s;
  config->rise_rate = settings.rise_rate_mps2;
}

}  // namespace

void SpeedArbiterNode::StartLiveTuning() {
  // The server starts from the parameter server's values of its names: those of the start-up settings
  // (the parameters of the same names, the initial mode, every mode's limits).
  LiveSettings start;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    start = CurrentSettings(live_);
  }
  private_nh_.setParam("active_mode", start.active_mode);
  private_nh_.setParam("mode_limits", start.mode_limits);
  private_nh_.setParam("preview_length", start.preview_length_m);
  private_nh_.setParam("verification", start.verification);
  private_nh_.setParam("time_budget", start.time_budget_s);
  private_nh_.setParam("fallback_speed", start.fallback_speed_mps);
  private_nh_.setParam("unknown_terrain_speed", start.unknown_terrain_speed_mps);
  private_nh_.setParam("hold_time", start.hold_time_s);
  private_nh_.setParam("rise_rate", start.rise_rate_mps2);
  private_nh_.setParam("last_refusal", std::string());
  reconfigure_server_ =
      std::make_unique<dynamic_reconfigure::Server<terrain_speed_arbiter::SpeedArbiterConfig>>(reconfigure_mutex_, private_nh_);
  reconfigure_server_->setCallback(
      [this](terrain_speed_arbiter::SpeedArbiterConfig& config, std::uint32_t level) { OnReconfigure(config, level); });
}

void SpeedArbiterNode::OnReconfigure(terrain_speed_arbiter::SpeedArbiterConfig& config, std::uint32_t /*level*/) {
  LiveConfiguration current;
  std::shared_ptr<const Arbiter> arbiter;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    current = live_;
    arbiter = arbiter_;
  }
  LiveChange change = ApplyLiveSettings(current, SettingsOf(config));
  std::shared_ptr<const Arbiter> rebuilt;
  if (change.status.ok && change.arbiter_changed && arbiter) {
    try {
      rebuilt = std::make_shared<const Arbiter>(arbiter->vehicle(), arbiter->database(), change.next.modes, change.next.options);
    } catch (const std::invalid_argument& error) {
      change.status = Status::Failure(error.what());
    }
  }
  if (!change.status.ok) {
    // Refused whole: the settings that stand are read back, with the reason.
    Fill(CurrentSettings(current), &config);
    config.last_refusal = change.status.reason;
    std::lock_guard<std::mutex> lock(mutex_);
    reconfigure_reason_ = change.status.reason;
    ROS_WARN_STREAM("speed_arbiter: settings refused, those in force kept: " << change.status.reason);
    return;
  }
  const bool first = !live_started_;
  live_started_ = true;
  const bool mode_changed = change.next.active_mode != current.active_mode;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const Status tuned = supervisor_.SetTuning(change.next.options.fail_safe);
    if (!tuned.ok) {  // ApplyLiveSettings checked the same options: not expected
      Fill(CurrentSettings(current), &config);
      config.last_refusal = tuned.reason;
      reconfigure_reason_ = tuned.reason;
      return;
    }
    if (rebuilt) arbiter_ = rebuilt;
    live_ = change.next;
    modes_ = live_.modes;
    options_.arbiter = live_.options;
    reconfigure_reason_.clear();
    if (!first) {
      ++live_generation_;
      supervisor_.HoldForSettingsChange();
      wake_pending_ = true;  // decide again on the latest map with the new settings
    }
  }
  if (mode_changed) {
    std::string message;
    SwitchMode(change.next.active_mode, &message);
  }
  if (!first) wake_worker_.notify_all();
  Fill(CurrentSettings(change.next), &config);
  config.last_refusal = "";
  if (!first) ROS_INFO_STREAM("speed_arbiter: settings changed" << (rebuilt ? " (arbiter rebuilt)" : ""));
}

void SpeedArbiterNode::PublishLiveSettings() {
  if (!reconfigure_server_) return;
  terrain_speed_arbiter::SpeedArbiterConfig config;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Fill(CurrentSettings(live_), &config);
  }
  reconfigure_server_->updateConfig(config);
}

}  // namespace tsa
