#pragma once
// libapriltag's tag families by name, with the functions that make and free
// each one. Internal to the detection module (libapriltag types stay out of
// public headers).

#include <apriltag/apriltag.h>

#include <string>

namespace camnet::detection_internal {

struct TagFamilyFunctions {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

// nullptr for a name libapriltag does not ship.
const TagFamilyFunctions* FindTagFamilyFunctions(const std::string& name);

// All names, comma separated.
std::string TagFamilyNames();

}  // namespace camnet::detection_internal
