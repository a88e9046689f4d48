// The sensor model's fields: the IR lookup table the readings come from, and
// the space sensor vectors are clustered in (the centres' space). The world
// (sim::WorldOptions) holds the IR table, phase 1's scoring
// (evolution::ScoreDef) and the controller (ctl::ControllerParams) hold both;
// each lists them with these macros, so that a field's name, type, range,
// meaning and the IR table's default are written here alone. A line is a
// line of a field list (evite/fields/field.hpp), its table file header byte
// given by the struct that has one (the controller) and left empty by the
// others.
//
// The sensor space's default is the struct's: the controller's is raw, code
// 0, which a table file without options holds (table_file.hpp); phase 1's
// scoring defaults to distance, the tree's clusters.sensor_space.
//
// Python reads the names as _core.SENSOR_MODEL: a field of the tree that is
// one of them gives every struct that holds it (evite.params).
#pragma once

#include "evite/fields/field.hpp"
#include "evite/robot/ir.hpp"

/// The IR table, with its header byte (or nothing).
#define EVITE_SENSOR_MODEL_IR_TABLE(F, byte)                                                                      \
  F(ir_table, ::evite::robot::IrTable, ::evite::robot::IrTable::Webots2022, ::evite::fields::kOptions, "",          \
    "the IR lookup table: Webots R2022's with its noise, or Webots 6-7's noise-free one", byte)

/// The sensor space, with the struct's default and its header byte (or nothing).
#define EVITE_SENSOR_MODEL_SPACE(F, def, byte)                                                                    \
  F(sensor_space, ::evite::robot::SensorSpace, def, ::evite::fields::kOptions, "",                                  \
    "the space sensor vectors are clustered in: raw IR values, linear in distance (the IR table inverted), or log "  \
    "of the raw value", byte)

/// Both, the sensor space first, as a struct that transforms readings holds them.
#define EVITE_SENSOR_MODEL_FIELDS(F, space_default, space_byte, table_byte) \
  EVITE_SENSOR_MODEL_SPACE(F, space_default, space_byte)                    \
  EVITE_SENSOR_MODEL_IR_TABLE(F, table_byte)

namespace evite::robot {

#define EVITE_SENSOR_MODEL_NAME(name, ...) #name,
/// The sensor model's field names, in the order EVITE_SENSOR_MODEL_FIELDS lists them.
inline constexpr const char* kSensorModelFields[] = {EVITE_SENSOR_MODEL_FIELDS(EVITE_SENSOR_MODEL_NAME, , , )};
#undef EVITE_SENSOR_MODEL_NAME
inline constexpr int kSensorModelFieldCount = sizeof kSensorModelFields / sizeof kSensorModelFields[0];

}  // namespace evite::robot
