// The browser page of `isocloud view` and the three.js modules it imports,
// built into the program (cmake/embed_assets.cmake), so that the viewer is
// served from the program's own bytes and works offline.
#pragma once

#include <cstddef>
#include <string_view>

namespace isocloud::cli {

struct WebAsset {
  const char* url;  // "/index.html", "/js/viewer.js", "/lib/three/three.module.js", ...
  const char* begin;
  const char* end;
};

extern const WebAsset isocloud_web_assets[];
extern const std::size_t isocloud_web_asset_count;

// The asset served at `url` ("/" is "/index.html"), or null.
const WebAsset* find_web_asset(std::string_view url);
// The Content-Type of a page file by its extension (.html, .js, .css).
const char* content_type_of(std::string_view url);

}  // namespace isocloud::cli
