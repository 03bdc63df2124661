// grit_shim.cpp - implementation of grit_shim.h over libsumo (C++17).
//
// Every entry point is noexcept and wraps its body in guard(), which turns any exception into
// a status code and a thread-local message. Nothing C++ crosses the C boundary.

#include "grit_shim.h"

#include <libsumo/libsumo.h>

#include <chrono>
#include <cstdio>
#include <unistd.h>
#include <cmath>
#include <exception>
#include <string>
#include <unordered_map>
#include <vector>

namespace {

thread_local std::string g_last_error;

template <typename F>
int guard(F &&body) noexcept {
    try {
        g_last_error.clear();
        return body();
    } catch (const libsumo::TraCIException &e) {
        g_last_error = e.what();
    } catch (const libsumo::FatalTraCIError &e) {
        g_last_error = e.what();
    } catch (const std::exception &e) {
        g_last_error = e.what();
    } catch (...) {
        g_last_error = "unknown C++ exception in libsumo";
    }
    if (g_last_error.empty()) {
        g_last_error = "SUMO raised an error without a message (see SUMO's output on stderr)";
    }
    return GRIT_ERR_SUMO;
}

int arg_error(const char *what) {
    g_last_error = what;
    return GRIT_ERR_ARG;
}

/// Process-wide string table; index 0 is "".
struct Interner {
    std::vector<std::string> strings{std::string()};
    std::unordered_map<std::string, uint32_t> index{{std::string(), 0}};

    uint32_t intern(const std::string &s) {
        auto it = index.find(s);
        if (it != index.end()) {
            return it->second;
        }
        auto id = static_cast<uint32_t>(strings.size());
        strings.push_back(s);
        index.emplace(s, id);
        return id;
    }

    void reset() {
        strings.assign(1, std::string());
        index.clear();
        index.emplace(std::string(), 0);
    }
};

/// Per-vehicle data that does not change while a vehicle runs, cached at first sight.
struct StaticInfo {
    bool known = false;
    uint32_t vtype = 0;
    uint32_t vclass = 0;
    double length = 0.0;
    double width = 0.0;
};

struct State {
    Interner strings;
    std::vector<StaticInfo> statics;                  // indexed by interned vehicle id
    std::unordered_map<uint32_t, uint32_t> type_class;  // interned type -> interned class
    std::vector<std::string> id_scratch;
    GritCounters counters{0, 0, 0, 0};

    void reset() {
        counters = GritCounters{0, 0, 0, 0};
        strings.reset();
        statics.clear();
        type_class.clear();
    }
};

State g_state;

const StaticInfo &statics_of(uint32_t vid, const std::string &id) {
    if (g_state.statics.size() <= vid) {
        g_state.statics.resize(vid + 1);
    }
    StaticInfo &info = g_state.statics[vid];
    if (!info.known) {
        const std::string type = libsumo::Vehicle::getTypeID(id);
        info.vtype = g_state.strings.intern(type);
        auto it = g_state.type_class.find(info.vtype);
        if (it == g_state.type_class.end()) {
            uint32_t cls = g_state.strings.intern(libsumo::VehicleType::getVehicleClass(type));
            it = g_state.type_class.emplace(info.vtype, cls).first;
        }
        info.vclass = it->second;
        info.length = libsumo::Vehicle::getLength(id);
        info.width = libsumo::Vehicle::getWidth(id);
        info.known = true;
    }
    return info;
}

/// Reads one vehicle's state with libsumo's getters: the motion fields always, the lane fields
/// when `lane_fields` (otherwise they are set to "none").
void read_vehicle(const std::string &id, GritVehicleRaw &r, bool lane_fields) {
    const uint32_t vid = g_state.strings.intern(id);
    const StaticInfo &info = statics_of(vid, id);
    const libsumo::TraCIPosition p = libsumo::Vehicle::getPosition(id);
    r.id = vid;
    r.vtype = info.vtype;
    r.vclass = info.vclass;
    r.x = p.x;
    r.y = p.y;
    r.angle = libsumo::Vehicle::getAngle(id);
    r.speed = libsumo::Vehicle::getSpeed(id);
    r.accel = libsumo::Vehicle::getAcceleration(id);
    r.lat_speed = libsumo::Vehicle::getLateralSpeed(id);
    if (lane_fields) {
        r.lane = g_state.strings.intern(libsumo::Vehicle::getLaneID(id));
        r.edge = g_state.strings.intern(libsumo::Vehicle::getRoadID(id));
        r.lane_index = libsumo::Vehicle::getLaneIndex(id);
        r.lane_pos = libsumo::Vehicle::getLanePosition(id);
        r.lat_pos = libsumo::Vehicle::getLateralLanePosition(id);
    } else {
        r.lane = 0;
        r.edge = 0;
        r.lane_index = libsumo::INVALID_INT_VALUE;
        r.lane_pos = libsumo::INVALID_DOUBLE_VALUE;
        r.lat_pos = libsumo::INVALID_DOUBLE_VALUE;
    }
    r.length = info.length;
    r.width = info.width;
}

/// One simulation step plus the running totals.
void do_step() {
    libsumo::Simulation::step();
    GritCounters &c = g_state.counters;
    c.steps += 1;
    c.departed += static_cast<uint64_t>(libsumo::Simulation::getDepartedNumber());
    c.arrived += static_cast<uint64_t>(libsumo::Simulation::getArrivedNumber());
    c.teleports += static_cast<uint64_t>(libsumo::Simulation::getStartingTeleportNumber());
}

/// Redirects fd 2 into a temporary file until finish(); then restores it and returns what was
/// written (also echoing it to the real stderr when asked).
class StderrCapture {
   public:
    StderrCapture() {
        std::fflush(stderr);
        file_ = std::tmpfile();
        saved_ = dup(2);
        if (file_ != nullptr && saved_ >= 0) {
            active_ = dup2(fileno(file_), 2) >= 0;
        }
    }
    ~StderrCapture() { finish(true); }
    StderrCapture(const StderrCapture &) = delete;
    StderrCapture &operator=(const StderrCapture &) = delete;

    std::string finish(bool echo) {
        std::string text;
        if (active_) {
            std::fflush(stderr);
            dup2(saved_, 2);
            active_ = false;
            std::rewind(file_);
            char buf[4096];
            size_t n;
            while ((n = std::fread(buf, 1, sizeof buf, file_)) > 0) {
                text.append(buf, n);
            }
            if (echo && !text.empty()) {
                std::fwrite(text.data(), 1, text.size(), stderr);
                std::fflush(stderr);
            }
        }
        if (saved_ >= 0) {
            close(saved_);
            saved_ = -1;
        }
        if (file_ != nullptr) {
            std::fclose(file_);
            file_ = nullptr;
        }
        // One line per message, without SUMO's "Quitting" trailer.
        std::string out;
        size_t start = 0;
        while (start < text.size()) {
            size_t end = text.find('\n', start);
            if (end == std::string::npos) end = text.size();
            std::string line = text.substr(start, end - start);
            start = end + 1;
            while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
            size_t first = line.find_first_not_of(' ');
            if (first == std::string::npos || line.find("Quitting") != std::string::npos) continue;
            line = line.substr(first);
            if (!out.empty()) out += "; ";
            out += line;
        }
        return out;
    }

   private:
    std::FILE *file_ = nullptr;
    int saved_ = -1;
    bool active_ = false;
};

std::vector<std::string> id_list(GritIdList which) {
    switch (which) {
        case GRIT_IDS_DEPARTED:
            return libsumo::Simulation::getDepartedIDList();
        case GRIT_IDS_ARRIVED:
            return libsumo::Simulation::getArrivedIDList();
        case GRIT_IDS_TELEPORT_STARTED:
            return libsumo::Simulation::getStartingTeleportIDList();
        case GRIT_IDS_RUNNING:
            return libsumo::Vehicle::getIDList();
    }
    throw std::invalid_argument("unknown id list");
}

}  // namespace

extern "C" {

const char *grit_last_error(void) { return g_last_error.c_str(); }

int grit_version(int32_t *api_version, const char **sumo_version) {
    static std::string version;
    return guard([&] {
        if (api_version == nullptr || sumo_version == nullptr) {
            return arg_error("grit_version: null output pointer");
        }
        const auto v = libsumo::Simulation::getVersion();
        version = v.second;
        *api_version = v.first;
        *sumo_version = version.c_str();
        return int(GRIT_OK);
    });
}

int grit_start(const char *const *argv, size_t argc) {
    return guard([&] {
        if (argv == nullptr && argc > 0) {
            return arg_error("grit_start: null argv");
        }
        std::vector<std::string> cmd;
        cmd.reserve(argc);
        for (size_t i = 0; i < argc; ++i) {
            if (argv[i] == nullptr) {
                return arg_error("grit_start: null argument");
            }
            cmd.emplace_back(argv[i]);
        }
        g_state.reset();
        // libsumo reports the details of a failed start (XML errors, unknown ids) only on
        // stderr; capture fd 2 meanwhile so that the error message carries them.
        StderrCapture capture;
        try {
            libsumo::Simulation::start(cmd);
        } catch (const std::exception &e) {
            std::string details = capture.finish(false);
            throw std::runtime_error(std::string(e.what()) + (details.empty() ? "" : ": " + details));
        }
        capture.finish(true);
        return int(GRIT_OK);
    });
}

int grit_step(void) {
    return guard([&] {
        do_step();
        return int(GRIT_OK);
    });
}

int grit_counters(GritCounters *out) {
    return guard([&] {
        if (out == nullptr) return arg_error("grit_counters: null output pointer");
        *out = g_state.counters;
        return int(GRIT_OK);
    });
}

int grit_close(void) {
    return guard([&] {
        if (libsumo::Simulation::isLoaded()) {
            libsumo::Simulation::close();
        }
        return int(GRIT_OK);
    });
}

int grit_is_loaded(int32_t *loaded) {
    return guard([&] {
        if (loaded == nullptr) return arg_error("grit_is_loaded: null output pointer");
        *loaded = libsumo::Simulation::isLoaded() ? 1 : 0;
        return int(GRIT_OK);
    });
}

int grit_time(double *time) {
    return guard([&] {
        if (time == nullptr) return arg_error("grit_time: null output pointer");
        *time = libsumo::Simulation::getTime();
        return int(GRIT_OK);
    });
}

int grit_delta_t(double *dt) {
    return guard([&] {
        if (dt == nullptr) return arg_error("grit_delta_t: null output pointer");
        *dt = libsumo::Simulation::getDeltaT();
        return int(GRIT_OK);
    });
}

int grit_min_expected(int32_t *n) {
    return guard([&] {
        if (n == nullptr) return arg_error("grit_min_expected: null output pointer");
        *n = libsumo::Simulation::getMinExpectedNumber();
        return int(GRIT_OK);
    });
}

int grit_vehicle_count(size_t *n) {
    return guard([&] {
        if (n == nullptr) return arg_error("grit_vehicle_count: null output pointer");
        *n = static_cast<size_t>(libsumo::Vehicle::getIDCount());
        return int(GRIT_OK);
    });
}

int grit_snapshot(GritVehicleRaw *out, size_t cap, size_t *n, uint32_t fields) {
    return guard([&] {
        if (n == nullptr || (out == nullptr && cap > 0)) return arg_error("grit_snapshot: null pointer");
        if ((fields & ~uint32_t(GRIT_FIELDS_MOTION | GRIT_FIELDS_LANE)) != 0) {
            return arg_error("grit_snapshot: unknown field bits");
        }
        const bool lane_fields = (fields & GRIT_FIELDS_LANE) != 0;
        g_state.id_scratch = libsumo::Vehicle::getIDList();
        const auto &ids = g_state.id_scratch;
        *n = ids.size();
        if (cap < ids.size()) {
            g_last_error = "grit_snapshot: buffer too small";
            return int(GRIT_ERR_BUFFER);
        }
        for (size_t i = 0; i < ids.size(); ++i) {
            read_vehicle(ids[i], out[i], lane_fields);
        }
        return int(GRIT_OK);
    });
}

int grit_ids(GritIdList which, uint32_t *out, size_t cap, size_t *n) {
    return guard([&] {
        if (n == nullptr || (out == nullptr && cap > 0)) return arg_error("grit_ids: null pointer");
        const std::vector<std::string> ids = id_list(which);
        *n = ids.size();
        if (cap < ids.size()) {
            g_last_error = "grit_ids: buffer too small";
            return int(GRIT_ERR_BUFFER);
        }
        for (size_t i = 0; i < ids.size(); ++i) {
            out[i] = g_state.strings.intern(ids[i]);
        }
        return int(GRIT_OK);
    });
}

int grit_string_count(size_t *n) {
    return guard([&] {
        if (n == nullptr) return arg_error("grit_string_count: null output pointer");
        *n = g_state.strings.strings.size();
        return int(GRIT_OK);
    });
}

int grit_string(uint32_t index, const char **ptr, size_t *len) {
    return guard([&] {
        if (ptr == nullptr || len == nullptr) return arg_error("grit_string: null output pointer");
        if (index >= g_state.strings.strings.size()) return arg_error("grit_string: index out of range");
        const std::string &s = g_state.strings.strings[index];
        *ptr = s.data();
        *len = s.size();
        return int(GRIT_OK);
    });
}

int grit_add_vehicle(const char *veh_id, const char *route_id, const char *const *edges, size_t n_edges,
                     const char *vtype, int32_t external) {
    return guard([&] {
        if (veh_id == nullptr || route_id == nullptr || (edges == nullptr && n_edges > 0)) {
            return arg_error("grit_add_vehicle: null pointer");
        }
        std::vector<std::string> route;
        route.reserve(n_edges);
        for (size_t i = 0; i < n_edges; ++i) {
            if (edges[i] == nullptr) return arg_error("grit_add_vehicle: null edge id");
            route.emplace_back(edges[i]);
        }
        libsumo::Route::add(route_id, route);
        const std::string type = (vtype == nullptr || *vtype == '\0') ? "DEFAULT_VEHTYPE" : vtype;
        libsumo::Vehicle::add(veh_id, route_id, type, "now");
        if (external != 0) {
            libsumo::Vehicle::setSpeedMode(veh_id, 0);
            libsumo::Vehicle::setLaneChangeMode(veh_id, 0);
        }
        return int(GRIT_OK);
    });
}

int grit_move_to_xy(const char *veh_id, const char *edge, int32_t lane_index, double x, double y, double angle,
                    int32_t keep_route) {
    return guard([&] {
        if (veh_id == nullptr) return arg_error("grit_move_to_xy: null vehicle id");
        libsumo::Vehicle::moveToXY(veh_id, edge == nullptr ? "" : edge, lane_index, x, y, angle, keep_route);
        return int(GRIT_OK);
    });
}

int grit_vehicle_length(const char *veh_id, double *length) {
    return guard([&] {
        if (veh_id == nullptr || length == nullptr) return arg_error("grit_vehicle_length: null pointer");
        *length = libsumo::Vehicle::getLength(veh_id);
        return int(GRIT_OK);
    });
}

int grit_vehicle_check(const char *veh_id, GritVehicleCheck *out) {
    return guard([&] {
        if (veh_id == nullptr || out == nullptr) return arg_error("grit_vehicle_check: null pointer");
        const std::string id(veh_id);
        const libsumo::TraCIPosition p = libsumo::Vehicle::getPosition(id);
        out->x = p.x;
        out->y = p.y;
        out->angle = libsumo::Vehicle::getAngle(id);
        out->speed = libsumo::Vehicle::getSpeed(id);
        out->accel = libsumo::Vehicle::getAcceleration(id);
        out->lat_speed = libsumo::Vehicle::getLateralSpeed(id);
        out->lane_pos = libsumo::Vehicle::getLanePosition(id);
        out->length = libsumo::Vehicle::getLength(id);
        out->width = libsumo::Vehicle::getWidth(id);
        return int(GRIT_OK);
    });
}

int grit_bench_cpp_loop(uint64_t steps, double *checksum, uint64_t *vehicle_states) {
    return guard([&] {
        if (checksum == nullptr || vehicle_states == nullptr) return arg_error("grit_bench_cpp_loop: null pointer");
        std::vector<GritVehicleRaw> buf;
        double sum = 0.0;
        uint64_t count = 0;
        constexpr double kDeg = M_PI / 180.0;
        for (uint64_t s = 0; s < steps; ++s) {
            do_step();
            const std::vector<std::string> ids = libsumo::Vehicle::getIDList();
            buf.resize(ids.size());
            for (size_t i = 0; i < ids.size(); ++i) {
                read_vehicle(ids[i], buf[i], true);
            }
            for (const GritVehicleRaw &r : buf) {
                const double a = r.angle * kDeg;
                const double cx = r.x - 0.5 * r.length * std::sin(a);
                const double cy = r.y - 0.5 * r.length * std::cos(a);
                // The same wrap to (-pi, pi] as the Rust API (rem_euclid), so checksums agree.
                double heading = std::fmod(M_PI / 2.0 - a + M_PI, 2.0 * M_PI);
                if (heading < 0.0) heading += 2.0 * M_PI;
                heading -= M_PI;
                if (heading == -M_PI) heading = M_PI;
                sum += cx + cy + heading + r.speed + r.accel + r.lat_speed + r.lane_pos;
            }
            count += buf.size();
        }
        *checksum = sum;
        *vehicle_states = count;
        return int(GRIT_OK);
    });
}

}  // extern "C"
