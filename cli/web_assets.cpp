#include "web_assets.h"

#include <array>
#include <utility>

namespace isocloud::cli {

const WebAsset* find_web_asset(std::string_view url) {
  if (url == "/") url = "/index.html";
  for (std::size_t i = 0; i < isocloud_web_asset_count; ++i) {
    if (url == isocloud_web_assets[i].url) return &isocloud_web_assets[i];
  }
  return nullptr;
}

const char* content_type_of(std::string_view url) {
  constexpr std::array<std::pair<std::string_view, const char*>, 3> types = {{
      {".html", "text/html; charset=utf-8"},
      // Not "text/...": cpp-httplib would compress it with brotli on every
      // request, 2.8 s for three.js; from this machine it is better sent as it is.
      {".js", "application/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
  }};
  for (const auto& [extension, type] : types) {
    if (url.ends_with(extension)) return type;
  }
  return "application/octet-stream";
}

}  // namespace isocloud::cli
