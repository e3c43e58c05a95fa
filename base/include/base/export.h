// BOKEH_API marks the public API of the installed libraries (base, postfx, engine). They are
// compiled with hidden visibility, so a shared build (-DBUILD_SHARED_LIBS=ON) exports what
// carries this mark and nothing else; a static build is unaffected.
#pragma once

#define BOKEH_API __attribute__((visibility("default")))
