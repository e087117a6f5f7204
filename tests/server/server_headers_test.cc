// Header hygiene of the server: its public headers bring neither MuJoCo, SQLite nor httplib.
#include "sigel/server/api.h"
#include "sigel/server/api_error.h"
#include "sigel/server/catalog.h"
#include "sigel/server/dashboard_server.h"
#include "sigel/server/event_hub.h"
#include "sigel/server/scene_export.h"
#include "sigel/server/served_experiment.h"
#include "sigel/server/static_files.h"

#ifdef mjVERSION_HEADER
#error "a server header includes <mujoco/mujoco.h>"
#endif
#ifdef SQLITE_VERSION
#error "a server header includes <sqlite3.h>"
#endif
#ifdef CPPHTTPLIB_VERSION
#error "a server header includes <httplib.h>"
#endif

#include <gtest/gtest.h>

namespace sigel::server {
namespace {

TEST(ServerHeaders, LeaveMujocoSqliteAndHttplibOut) { SUCCEED(); }

}  // namespace
}  // namespace sigel::server
