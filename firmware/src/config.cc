// The config file: JSON, checked key by key (see config.h).
#include "mocap/firmware/config.h"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <arpa/inet.h>

namespace mocap::firmware {
namespace {

using nlohmann::json;

// Reads one JSON object's keys into fields, remembering which keys it used, so that whatever is
// left is an unknown key. The first problem wins; later reads are no-ops.
class Reader {
 public:
  Reader(const json& object, std::string prefix, std::string* error)
      : object_(object), prefix_(std::move(prefix)), error_(error) {}

  std::string key_name(const std::string& key) const { return prefix_ + key; }

  template <typename T>
  void number(const std::string& key, T& value, double lo, double hi) {
    const json* v = find(key);
    if (!v) return;
    if (!v->is_number() || (std::is_integral_v<T> && !v->is_number_integer())) {
      fail(key, std::is_integral_v<T> ? "must be a whole number" : "must be a number");
      return;
    }
    const double d = v->get<double>();
    if (!(d >= lo && d <= hi)) {
      std::ostringstream s;
      s << "must be between " << lo << " and " << hi << " (got " << v->dump() << ")";
      fail(key, s.str());
      return;
    }
    value = v->get<T>();
  }
  void boolean(const std::string& key, bool& value) {
    const json* v = find(key);
    if (!v) return;
    if (!v->is_boolean()) return fail(key, "must be true or false");
    value = v->get<bool>();
  }
  void string(const std::string& key, std::string& value) {
    const json* v = find(key);
    if (!v) return;
    if (!v->is_string()) return fail(key, "must be a string");
    value = v->get<std::string>();
  }
  // A nested object, or nullptr (missing, or an error was recorded).
  const json* object(const std::string& key) {
    const json* v = find(key);
    if (v && !v->is_object()) {
      fail(key, "must be an object");
      return nullptr;
    }
    return v;
  }
  void fail(const std::string& key, const std::string& message) {
    if (error_->empty()) *error_ = key_name(key) + ": " + message;
  }
  // Call last: refuses keys nobody read.
  void refuse_unknown() {
    for (const auto& [key, value] : object_.items())
      if (!used_.count(key) && error_->empty()) *error_ = "unknown key \"" + key_name(key) + "\"";
  }

 private:
  const json* find(const std::string& key) {
    used_.insert(key);
    if (!error_->empty()) return nullptr;
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }

  const json& object_;
  std::string prefix_;
  std::string* error_;
  std::set<std::string> used_;
};

void read_camera(const json& j, CameraConfig& c, std::string* error) {
  Reader r(j, "camera.", error);
  r.string("id", c.id);
  r.number("width", c.width, 64, 4096);
  r.number("height", c.height, 48, 4096);
  r.number("fps", c.fps, 1, 240);
  if (error->empty() && c.fps != 30 && c.fps != 60)
    r.fail("fps", "must be 30 or 60 (got " + std::to_string(c.fps) + ")");
  r.number("buffers", c.buffers, 2, 32);
  r.boolean("rotate_180", c.rotate_180);
  r.number("stall_timeout_s", c.stall_timeout_s, 0.05, 60);
  r.number("retry_interval_s", c.retry_interval_s, 0.0, 3600);
  r.refuse_unknown();
}

void read_gpio(const json& j, GpioConfig& g, std::string* error) {
  Reader r(j, "gpio.", error);
  r.string("chip", g.chip);
  if (error->empty() && g.chip.empty()) r.fail("chip", "must not be empty");
  r.number("record_line", g.record_line, 0, 1023);
  r.number("mark_line", g.mark_line, 0, 1023);
  r.number("ready_led_line", g.ready_led_line, 0, 1023);
  r.number("rec_led_line", g.rec_led_line, 0, 1023);
  r.number("fault_led_line", g.fault_led_line, 0, 1023);
  r.boolean("buttons_active_low", g.buttons_active_low);
  r.number("debounce_ms", g.debounce_ms, 0, 500);
  r.number("hold_to_shutdown_s", g.hold_to_shutdown_s, 0.5, 60);
  r.refuse_unknown();
  if (error->empty()) {
    const std::set<int> lines{g.record_line, g.mark_line, g.ready_led_line, g.rec_led_line,
                              g.fault_led_line};
    if (lines.size() != 5) *error = "gpio: the five lines must all be different";
  }
}

void read_decoder(const json& j, DecoderOptions& d, std::string* error) {
  Reader r(j, "decoder.", error);
  r.number("lag", d.lag, 1, 120);
  std::string cost(cost_name(d.cost));
  r.string("cost", cost);
  if (error->empty()) {
    if (const auto c = cost_from_name(cost))
      d.cost = *c;
    else
      r.fail("cost", "must be depth_change, velocity, angular or hmm (got \"" + cost + "\")");
  }
  r.number("noise_px", d.noise_px, 0.01, 20);
  r.boolean("follow_floor", d.follow_floor);
  r.boolean("follow_face", d.follow_face);
  r.refuse_unknown();
}

void read_keypoints(const json& j, KeypointsConfig& k, std::string* error) {
  Reader r(j, "keypoints.", error);
  r.string("model", k.model);
  if (error->empty() && k.model != "lite" && k.model != "full")
    r.fail("model", "must be lite or full (got \"" + k.model + "\")");
  r.string("models_dir", k.models_dir);
  r.number("threads", k.threads, 0, 64);
  r.number("interval", k.interval, 1, 4);
  r.boolean("heatmap_refinement", k.heatmap_refinement);
  r.boolean("depth_cues", k.depth_cues);
  r.number("depth_weight", k.depth_weight, 0, 4096);
  r.number("presence_threshold", k.presence_threshold, 0.01, 0.99);
  r.refuse_unknown();
}

void read_web(const json& j, WebConfig& w, std::string* error) {
  Reader r(j, "web.", error);
  r.boolean("enabled", w.enabled);
  r.string("bind", w.bind);
  if (error->empty()) {
    unsigned char address[16];
    if (::inet_pton(AF_INET, w.bind.c_str(), address) != 1 &&
        ::inet_pton(AF_INET6, w.bind.c_str(), address) != 1)
      r.fail("bind", "must be an IPv4 or IPv6 address, e.g. 0.0.0.0 (got \"" + w.bind + "\")");
  }
  r.number("port", w.port, 0, 65535);
  r.string("password_file", w.password_file);
  if (error->empty() && w.password_file.empty()) r.fail("password_file", "must not be empty");
  r.string("first_boot_password_file", w.first_boot_password_file);
  if (error->empty() && !w.first_boot_password_file.empty() &&
      w.first_boot_password_file == w.password_file)
    r.fail("first_boot_password_file", "must not be the password file");
  r.refuse_unknown();
}

}  // namespace

std::string_view tracker_name(TrackerKind kind) {
  return kind == TrackerKind::skin ? "skin" : "network";
}

int keypoint_threads(const KeypointsConfig& k) {
  if (k.threads > 0) return k.threads;
  const unsigned cores = std::thread::hardware_concurrency();
  return static_cast<int>(std::clamp(cores, 1U, 4U));
}

Result<BoxConfig> parse_config(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number like 1e400
    return Error{source + ": not valid JSON: " + e.what()};
  }
  if (!j.is_object()) return Error{source + ": expected a JSON object"};
  BoxConfig c;
  std::string error;
  Reader r(j, "", &error);
  r.string("output_dir", c.output_dir);
  if (error.empty() && c.output_dir.empty()) r.fail("output_dir", "must not be empty");
  std::string body(body_name(c.body));
  r.string("body", body);
  if (error.empty()) {
    if (const auto b = body_from_name(body))
      c.body = *b;
    else
      r.fail("body", "must be upper or full (got \"" + body + "\")");
  }
  r.number("dancer_height_m", c.dancer_height_m, 0.5, 2.5);
  r.number("metres_per_pixel", c.metres_per_pixel, 1e-5, 1.0);
  r.string("shutdown_command", c.shutdown_command);
  std::string tracker(tracker_name(c.tracker));
  r.string("tracker", tracker);
  if (error.empty()) {
    if (tracker == "network" || tracker == "skin")
      c.tracker = tracker == "skin" ? TrackerKind::skin : TrackerKind::network;
    else
      r.fail("tracker", "must be network or skin (got \"" + tracker + "\")");
  }
  r.string("skin_model", c.skin_model);
  r.string("prior", c.prior);
  r.number("prior_weight", c.prior_weight, 0, 100);
  r.boolean("anatomical_prior", c.anatomical_prior);
  if (const json* o = r.object("camera")) read_camera(*o, c.camera, &error);
  if (const json* o = r.object("keypoints")) read_keypoints(*o, c.keypoints, &error);
  if (const json* o = r.object("gpio")) read_gpio(*o, c.gpio, &error);
  if (const json* o = r.object("decoder")) read_decoder(*o, c.decoder, &error);
  if (const json* o = r.object("calibration")) {
    Reader cr(*o, "calibration.", &error);
    cr.boolean("enabled", c.calibration.enabled);
    cr.number("seconds", c.calibration.seconds, 0.2, 10);
    cr.refuse_unknown();
  }
  if (const json* o = r.object("take")) {
    Reader tr(*o, "take.", &error);
    tr.boolean("review_video", c.take.review_video);
    tr.boolean("browser_video", c.take.browser_video);
    tr.number("flush_interval_s", c.take.flush_interval_s, 0.05, 1.0);
    tr.number("max_seconds", c.take.max_seconds, 1, 24 * 3600);
    tr.refuse_unknown();
  }
  if (const json* o = r.object("web")) read_web(*o, c.web, &error);
  r.refuse_unknown();
  if (!error.empty()) return Error{source + ": " + error};
  return c;
}

Result<BoxConfig> load_config(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot read the config file"};
  std::ostringstream s;
  s << in.rdbuf();
  return parse_config(s.str(), path);
}

json config_to_json(const BoxConfig& c) {
  return json{
      {"output_dir", c.output_dir},
      {"body", std::string(body_name(c.body))},
      {"dancer_height_m", c.dancer_height_m},
      {"metres_per_pixel", c.metres_per_pixel},
      {"shutdown_command", c.shutdown_command},
      {"tracker", std::string(tracker_name(c.tracker))},
      {"skin_model", c.skin_model},
      {"prior", c.prior},
      {"prior_weight", c.prior_weight},
      {"anatomical_prior", c.anatomical_prior},
      {"camera",
       {{"id", c.camera.id},
        {"width", c.camera.width},
        {"height", c.camera.height},
        {"fps", c.camera.fps},
        {"buffers", c.camera.buffers},
        {"rotate_180", c.camera.rotate_180},
        {"stall_timeout_s", c.camera.stall_timeout_s},
        {"retry_interval_s", c.camera.retry_interval_s}}},
      {"keypoints",
       {{"model", c.keypoints.model},
        {"models_dir", c.keypoints.models_dir},
        {"threads", c.keypoints.threads},
        {"interval", c.keypoints.interval},
        {"heatmap_refinement", c.keypoints.heatmap_refinement},
        {"depth_cues", c.keypoints.depth_cues},
        {"depth_weight", c.keypoints.depth_weight},
        {"presence_threshold", c.keypoints.presence_threshold}}},
      {"gpio",
       {{"chip", c.gpio.chip},
        {"record_line", c.gpio.record_line},
        {"mark_line", c.gpio.mark_line},
        {"ready_led_line", c.gpio.ready_led_line},
        {"rec_led_line", c.gpio.rec_led_line},
        {"fault_led_line", c.gpio.fault_led_line},
        {"buttons_active_low", c.gpio.buttons_active_low},
        {"debounce_ms", c.gpio.debounce_ms},
        {"hold_to_shutdown_s", c.gpio.hold_to_shutdown_s}}},
      {"decoder",
       {{"lag", c.decoder.lag},
        {"cost", std::string(cost_name(c.decoder.cost))},
        {"noise_px", c.decoder.noise_px},
        {"follow_floor", c.decoder.follow_floor},
        {"follow_face", c.decoder.follow_face}}},
      {"calibration", {{"enabled", c.calibration.enabled}, {"seconds", c.calibration.seconds}}},
      {"take",
       {{"review_video", c.take.review_video},
        {"browser_video", c.take.browser_video},
        {"flush_interval_s", c.take.flush_interval_s},
        {"max_seconds", c.take.max_seconds}}},
      {"web",
       {{"enabled", c.web.enabled},
        {"bind", c.web.bind},
        {"port", c.web.port},
        {"password_file", c.web.password_file},
        {"first_boot_password_file", c.web.first_boot_password_file}}},
  };
}

}  // namespace mocap::firmware
