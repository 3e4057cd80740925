#pragma once

// JSON files a user writes (scenes, end-point targets, joint maps) parsed with nlohmann-json,
// with errors a user can act on: the file, the line, the JSON path of the value and what is
// wrong, e.g. "scene.json:4: /characters/0/retarget/age: number overflow parsing '1e999'".

#include <nlohmann/json.hpp>
#include <string>

namespace trajex::scene {

// Parses `text` read from `path`; throws core::InputError naming path:line and the JSON path.
nlohmann::json parseJsonText(const std::string& text, const std::string& path);

}  // namespace trajex::scene
