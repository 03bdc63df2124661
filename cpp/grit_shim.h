/*
 * grit_shim.h - the C interface of grit-sumo's shim over libsumo (SUMO 1.28.0).
 *
 * Every function is extern "C" and noexcept: a C++ exception inside is caught and turned into
 * a non-zero status; grit_last_error() then returns SUMO's message (thread-local, valid until
 * the next shim call on the same thread). Only plain C types, const char* and caller-owned
 * arrays cross this boundary. The Rust declarations in src/sumo/ffi_generated.rs are generated
 * from this header by bindgen.
 *
 * Strings are interned: the shim keeps a process-wide table of every vehicle, lane, edge, type
 * and class name it has reported, and state records carry indices into it. Index 0 is always
 * the empty string (SUMO's "no lane" / "no edge"). Callers mirror the table incrementally with
 * grit_string_count() and grit_string().
 */
#ifndef GRIT_SHIM_H
#define GRIT_SHIM_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Status codes returned by the shim. */
typedef enum GritStatus {
    /** Success. */
    GRIT_OK = 0,
    /** SUMO (or the C++ runtime) raised an error; see grit_last_error(). */
    GRIT_ERR_SUMO = 1,
    /** The caller's array is too small; the required length was written to the count output. */
    GRIT_ERR_BUFFER = 2,
    /** An argument was invalid (null pointer, unknown index). */
    GRIT_ERR_ARG = 3
} GritStatus;

/** The state of one vehicle in one step, exactly as SUMO reports it (no unit conversion). */
typedef struct GritVehicleRaw {
    /** Interned vehicle id. */
    uint32_t id;
    /** Interned lane id (0 when the vehicle is on no lane). */
    uint32_t lane;
    /** Interned edge id (0 when on no edge). */
    uint32_t edge;
    /** Interned vehicle type id. */
    uint32_t vtype;
    /** Interned vehicle class name (for example "passenger"). */
    uint32_t vclass;
    /** Lane index (-2^30 when none). */
    int32_t lane_index;
    /** Front-bumper x (m); -2^30 when invalid. */
    double x;
    /** Front-bumper y (m). */
    double y;
    /** Navigation angle in degrees: 0 = north, clockwise. */
    double angle;
    /** Speed (m/s). */
    double speed;
    /** Longitudinal acceleration (m/s^2). */
    double accel;
    /** Lateral speed (m/s, positive to the left). */
    double lat_speed;
    /** Position along the lane (m, of the front bumper). */
    double lane_pos;
    /** Lateral offset from the lane centre (m, positive to the left). */
    double lat_pos;
    /** Vehicle length (m). */
    double length;
    /** Vehicle width (m). */
    double width;
} GritVehicleRaw;

/** The last error message on this thread ("" if none). Never null. */
const char *grit_last_error(void);

/** Writes the libsumo API version and SUMO's version string (a pointer into static storage). */
int grit_version(int32_t *api_version, const char **sumo_version);

/**
 * Starts a simulation with SUMO's command line `argv[0..argc]` (`argv[0]` is ignored by SUMO).
 * Resets the string table.
 */
int grit_start(const char *const *argv, size_t argc);

/** Advances the simulation by one step (and updates the counters of grit_counters()). */
int grit_step(void);

/** Totals since grit_start(), updated by every grit_step(). */
typedef struct GritCounters {
    /** Number of steps taken. */
    uint64_t steps;
    /** Vehicles inserted into the network. */
    uint64_t departed;
    /** Vehicles that arrived (left the network). */
    uint64_t arrived;
    /** Teleports started (jams, collisions); 0 with teleporting off and no collision. */
    uint64_t teleports;
} GritCounters;

/** Writes the totals since grit_start(). */
int grit_counters(GritCounters *out);

/** Closes the simulation (flushes SUMO's outputs). Safe to call when none is loaded. */
int grit_close(void);

/** Writes 1 when a simulation is loaded, else 0. */
int grit_is_loaded(int32_t *loaded);

/** Writes the current simulation time (s). */
int grit_time(double *time);

/** Writes the step length (s). */
int grit_delta_t(double *dt);

/** Writes the number of vehicles still expected (running plus waiting to be inserted). */
int grit_min_expected(int32_t *n);

/** Writes the number of vehicles in the network now. */
int grit_vehicle_count(size_t *n);

/** Which groups of fields grit_snapshot() reads (bit flags). */
typedef enum GritFields {
    /** Position, angle, speed, acceleration, lateral speed (and the static id, type, class,
        length and width, which every snapshot fills). */
    GRIT_FIELDS_MOTION = 1,
    /** Lane and edge ids, lane index, position along and offset from the lane. */
    GRIT_FIELDS_LANE = 2,
} GritFields;

/**
 * Fills out[0..cap] with the state of every vehicle in the network (in SUMO's id order) and
 * writes the number of vehicles to *n. Returns GRIT_ERR_BUFFER (and fills nothing) when cap < *n.
 * Reads the groups of `fields` (GritFields bits; GRIT_FIELDS_MOTION is always read); fields of
 * groups not read are "none": lane and edge 0, lane_index, lane_pos and lat_pos -2^30.
 */
int grit_snapshot(GritVehicleRaw *out, size_t cap, size_t *n, uint32_t fields);

/** Which id list grit_ids() reads. */
typedef enum GritIdList {
    /** Vehicles that departed (were inserted) in the last step. */
    GRIT_IDS_DEPARTED = 0,
    /** Vehicles that arrived (left the network) in the last step. */
    GRIT_IDS_ARRIVED = 1,
    /** Vehicles that started teleporting in the last step. */
    GRIT_IDS_TELEPORT_STARTED = 2,
    /** Vehicles in the network now. */
    GRIT_IDS_RUNNING = 3
} GritIdList;

/**
 * Writes the interned ids of one id list to out[0..cap] and the list's length to *n.
 * Returns GRIT_ERR_BUFFER (and fills nothing) when cap < *n.
 */
int grit_ids(GritIdList which, uint32_t *out, size_t cap, size_t *n);

/** Writes the number of strings in the intern table. */
int grit_string_count(size_t *n);

/** Writes a pointer to interned string `index` (not NUL-terminated) and its length in bytes. */
int grit_string(uint32_t index, const char **ptr, size_t *len);

/**
 * Adds a route of `n_edges` edges and a vehicle on it, departing now, of vehicle type `vtype`
 * (NULL or "" for SUMO's default type). When `external` is non-zero the vehicle's speed mode
 * and lane-change mode are set to 0 so that it goes exactly where moveToXY puts it.
 */
int grit_add_vehicle(const char *veh_id, const char *route_id, const char *const *edges, size_t n_edges,
                     const char *vtype, int32_t external);

/**
 * Places a vehicle at front-bumper position (x, y) with navigation angle `angle` (degrees),
 * as libsumo::Vehicle::moveToXY(id, edge, lane_index, x, y, angle, keep_route).
 */
int grit_move_to_xy(const char *veh_id, const char *edge, int32_t lane_index, double x, double y, double angle,
                    int32_t keep_route);

/** Writes the vehicle's length (m) (from its type). */
int grit_vehicle_length(const char *veh_id, double *length);

/** The state of one vehicle through SUMO's individual getters (for cross-checks), uninterned. */
typedef struct GritVehicleCheck {
    /** Vehicle::getPosition x. */
    double x;
    /** Vehicle::getPosition y. */
    double y;
    /** Vehicle::getAngle. */
    double angle;
    /** Vehicle::getSpeed. */
    double speed;
    /** Vehicle::getAcceleration. */
    double accel;
    /** Vehicle::getLateralSpeed. */
    double lat_speed;
    /** Vehicle::getLanePosition. */
    double lane_pos;
    /** Vehicle::getLength. */
    double length;
    /** Vehicle::getWidth. */
    double width;
} GritVehicleCheck;

/** Reads one vehicle's state with separate libsumo getters (slow path, used by tests). */
int grit_vehicle_check(const char *veh_id, GritVehicleCheck *out);

/**
 * Benchmark baseline: runs `steps` simulation steps entirely in C++, reading every vehicle's
 * state each step with the same getters and conversion as grit_snapshot() plus the centre /
 * heading conversion the Rust API does, into a C++-owned buffer. Writes a checksum of the
 * converted values and the number of vehicle-states read.
 */
int grit_bench_cpp_loop(uint64_t steps, double *checksum, uint64_t *vehicle_states);

#ifdef __cplusplus
}
#endif

#endif /* GRIT_SHIM_H */
