// Header hygiene: a caller of the experiment engine, the store, the evolution, the evaluators or
// the renderer includes our public headers without getting <mujoco/mujoco.h>, <sqlite3.h> or
// <EGL/egl.h>. This file includes them all first; it fails to compile if any came along.
#include "sigel/common/text_file.h"
#include "sigel/config/experiment.h"
#include "sigel/eval/cached_evaluator.h"
#include "sigel/eval/episode_evaluation.h"
#include "sigel/eval/evaluator.h"
#include "sigel/eval/mpi_session.h"
#include "sigel/eval/serial_evaluator.h"
#include "sigel/eval/shared_evaluator.h"
#include "sigel/eval/thread_evaluator.h"
#include "sigel/evo/evolution.h"
#include "sigel/experiment/observer.h"
#include "sigel/experiment/output_folder.h"
#include "sigel/experiment/run_set.h"
#include "sigel/experiment/stop_token.h"
#include "sigel/export/c_controller.h"
#include "sigel/render/camera_path.h"
#include "sigel/render/frame_renderer.h"
#include "sigel/render/offscreen_context.h"
#include "sigel/render/video_renderer.h"
#include "sigel/render/video_writer.h"
#include "sigel/sim/episode.h"
#include "sigel/sim/episode_result.h"
#include "sigel/sim/fitness.h"
#include "sigel/sim/mujoco_errors.h"
#include "sigel/sim/mujoco_ptr.h"
#include "sigel/sim/robot.h"
#include "sigel/sim/trajectory.h"
#include "sigel/sigel13/rrb_robot.h"
#include "sigel/sigel13/vrml_mesh.h"
#include "sigel/store/store.h"

#ifdef mjVERSION_HEADER
#error "a public header includes <mujoco/mujoco.h>"
#endif
#ifdef EGL_VERSION_1_0
#error "a public header includes <EGL/egl.h>"
#endif
#ifdef SQLITE_VERSION
#error "a public header includes <sqlite3.h>"
#endif

#include <gtest/gtest.h>

namespace sigel {
namespace {

TEST(HeaderHygiene, PublicHeadersLeaveMujocoAndSqliteOut) {
  // the check is the compilation above; this records that it ran
  SUCCEED();
}

}  // namespace
}  // namespace sigel
