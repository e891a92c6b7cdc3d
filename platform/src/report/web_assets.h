// JavaScript embedded in the host at build time, for pages that must work
// offline from one file: three.js and its OrbitControls (the npm package
// `three`, pinned in web/package.json and fetched into web/node_modules by
// scripts/install-deps.sh) and the project's own scripts (web/src/*.js).
// cmake/EmbedWeb.cmake turns the files into the byte arrays behind these
// functions (a generated source in the build folder).
#ifndef BIS_HOST_REPORT_WEB_ASSETS_H_
#define BIS_HOST_REPORT_WEB_ASSETS_H_

#include <string>
#include <string_view>

namespace bis::host {

/// three.js's self-contained ES module build (build/three.module.min.js).
std::string_view three_module_js();
/// examples/jsm/controls/OrbitControls.js; it imports from 'three'.
std::string_view orbit_controls_js();
/// The embedded package's version ("0.160.0").
const char* three_version();

/// web/src/replay_player.js: the replay page's player, a classic script
/// (the controls, the top view in SVG, the choice of view). It publishes
/// window.bisReplay: the data (`data`), `on(listener)` (listener.draw(frame)
/// after each drawn frame, listener.view(name) when the shown view changes)
/// and `unavailable(why)` (the 3-D view cannot run: show the top view with a
/// note).
std::string_view replay_player_js();
/// web/src/replay_viewer.js: the replay page's 3-D view, a module that
/// imports three.js through the page's import map and draws what the player
/// tells it to.
std::string_view replay_viewer_js();

/// A `data:text/javascript;base64,...` URL holding `source`.
std::string javascript_data_url(std::string_view source);

}  // namespace bis::host

#endif  // BIS_HOST_REPORT_WEB_ASSETS_H_
