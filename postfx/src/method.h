// What a depth-of-field method is to the chain: its registry entry, its parameter check, and
// a factory for its CPU passes on one target. DepthOfField runs the shared passes (CoC,
// downsample, composite) and, between them, whatever passes the method's chain lists.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "postfx/dof.h"
#include "postfx/image.h"
#include "postfx/methods.h"

namespace postfx {

// What the shared passes leave for a method: the quarter-res colour, which a method may
// overwrite once its first pass has read it, the quarter-res CoC, and the full-res CoC (only
// for a method that downsamples or composites itself; the others' shared passes make the CoC
// from the depth where they need it, so no full-res CoC is kept). A method that composites
// itself also reads the frame: `frame` points at the colour, depth and output of the frame
// being processed, and `coc_params` at its lens (set before prepare(); a game may change it
// between frames), valid while passes run. `threads`: how many bands a banded pass runs as.
// A method that streams (MethodModule::streams) gets the quarter-res colour and CoC only once
// the passes run one by one (empty views until then), and the shared kernels, which its
// streamed pass runs row by row inside its bands.
struct CocParams;
struct SharedKernels;
struct HalfRes {
  RgbView color;
  ImageView coc;  // written only by a method that downsamples itself
  ConstImageView full_coc;
  const DepthOfField::FrameIo* frame = nullptr;
  const CocParams* coc_params = nullptr;  // the lens of the frame being processed
  int threads = 1;
  int width = 0, height = 0;  // the quarter-res size, whether or not color is allocated
  const SharedKernels* shared = nullptr;
};

// One of a method's passes, bound to its buffers: fills rows [y0, y1) of its output, which has
// `rows` rows (0: the quarter-res height). Rows never depend on each other's results, so the
// rows of one pass may run on any number of threads. A pass that keeps state per band (a
// rolling band of rows, rolling_band.h) sets run_band instead of run: it runs as one band per
// thread, run_band(band, y0, y1) with band < HalfRes::threads, then finish() once all are done.
struct MethodPass {
  std::string name;
  std::function<void(int y0, int y1)> run;
  int rows = 0;
  std::function<void(int band, int y0, int y1)> run_band = nullptr;
  std::function<void()> finish = nullptr;
};

// A method's CPU passes for one target: its tables (made at construction), its temporaries
// and its passes (made by prepare()).
class MethodChain {
 public:
  virtual ~MethodChain() = default;
  // Allocates the temporaries for this quarter-res frame and binds the passes to `half`.
  virtual void prepare(const HalfRes& half) = 0;
  virtual const std::vector<MethodPass>& passes() const = 0;
  // The quarter-res result of the last passes (run one by one, for a method that streams).
  virtual ConstRgbView blurred() const = 0;
  // For a method that streams: the whole chain (downsample, quarter-res CoC, the method's rows,
  // composite) as one banded pass from the frame to its output (valid after prepare()).
  virtual const MethodPass* streamed() const { return nullptr; }
  virtual std::size_t working_bytes() const = 0;
};

struct MethodModule {
  MethodInfo info;
  // The names of the chain's passes, in order (known before any frame).
  std::vector<std::string> pass_names;
  // Whether the method's first pass makes the quarter-res colour and CoC itself, and whether
  // its last pass writes the output itself; then the shared downsample or composite does not
  // run (a layered method keeps the foreground's share of a 2x2 block apart, and blends more
  // than one quarter-res image over the sharp frame).
  bool downsamples = false;
  bool composites = false;
  // Empty when these parameters (only names from info.params) are usable, else one sentence.
  std::string (*validate)(const MethodParams& params);
  // hwy_target 0 is the scalar reference; otherwise a Highway target bit this build compiled.
  std::unique_ptr<MethodChain> (*make_chain)(const MethodParams& params, std::int64_t hwy_target);
  // Whether DepthOfField::apply() runs the chain's streamed() pass instead of the passes one by
  // one, so that no whole quarter-res image is kept (issue 13's working memory). The passes one
  // by one still run the same rows (tests, benchmarks), on whole images made on first use.
  bool streams = false;
};

// The factory every method's module names: its chain class, built from its parameters and target.
template <class Chain>
std::unique_ptr<MethodChain> make_chain_of(const MethodParams& params, std::int64_t hwy_target) {
  return std::make_unique<Chain>(params, hwy_target);
}

// The registry (src/registry.cpp): every method's module, in the order of methods().
const std::vector<const MethodModule*>& method_modules();
// Throws std::invalid_argument naming the known methods when there is none of this name.
const MethodModule& method_module(std::string_view name);

}  // namespace postfx
