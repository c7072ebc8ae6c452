// data/marker_tables.h — text marker tables: OpenSim TRC and OptiTrack Motive CSV export.
//
// Contract
//   read_trc(path): tab-separated TRC (PathFileType 4). Header line 3 gives DataRate, NumFrames,
//   NumMarkers, Units (mm, cm, m); line 4 the marker names; data lines "Frame# Time x1 y1 z1 ...".
//   Empty cells are missing markers (NaN). up_axis "y" (OpenSim).
//   read_motive_csv(path): the Motive CSV export: a metadata row (Format Version, Export Frame
//   Rate, Length Units, ...), then Type / Name / ID / (Parent) / Position-Rotation rows, the
//   "Frame,Time (Seconds),X,Y,Z,..." header and data rows. Every Position X,Y,Z triple of a
//   Marker, Rigid Body or Bone column becomes a labelled marker (names made unique). Rotation
//   columns are skipped. Empty cells are missing (NaN). up_axis "y" (Motive's default).
//   Both fail with "FILE:LINE: expected ..." on wrong cell counts, bad numbers or a missing header.
#pragma once

#include <string>

#include "data/markers.h"

namespace stickbot::data {

MarkerTable read_trc(const std::string& path);
MarkerTable parse_trc(const std::string& source, const std::string& text);
MarkerTable read_motive_csv(const std::string& path);
MarkerTable parse_motive_csv(const std::string& source, const std::string& text);

// Writers (atomic), used by `data export --format csv` and to make test fixtures.
std::string format_trc(const MarkerTable& m);

}  // namespace stickbot::data
