build-iso/src/ui/ui_ops.o: src/ui/ui_ops.c src/ui/../alg/calc.h \
 src/ui/../alg/../core/err.h src/ui/../alg/../core/img.h \
 src/ui/../alg/../core/err.h src/ui/../alg/filt.h src/ui/../alg/hist.h \
 src/ui/../alg/histeq.h src/ui/../alg/iwin.h src/ui/../alg/oslice.h \
 src/ui/../alg/../core/vol.h src/ui/../alg/../core/mat.h \
 src/ui/../alg/pctl.h src/ui/../alg/probe.h src/ui/../alg/roi.h \
 src/ui/../alg/bspline.h src/ui/../alg/rot.h src/ui/../alg/zoom.h \
 src/ui/../core/orient.h src/ui/../core/mat.h src/ui/../io/vio.h \
 src/ui/../io/../core/err.h src/ui/../io/../core/img.h \
 src/ui/../io/../core/vol.h src/ui/../io/raw.h src/ui/../out/out_png.h \
 src/ui/../out/../core/err.h src/ui/../out/../core/pix.h \
 src/ui/../out/../core/err.h src/ui/../out/../core/img.h \
 src/ui/../out/plot.h src/ui/ui_int.h src/ui/../job/sched.h \
 src/ui/../job/../core/err.h src/ui/../job/job.h \
 src/ui/../job/../core/progress.h src/ui/../script/key.h \
 src/ui/../script/../core/err.h src/ui/../script/menu.h \
 src/ui/../script/key.h src/ui/../script/optable.h \
 src/ui/../script/menu.h src/ui/ui.h src/ui/../core/img.h \
 src/ui/../core/pix.h src/ui/../core/vol.h src/ui/../out/term.h
src/ui/../alg/calc.h:
src/ui/../alg/../core/err.h:
src/ui/../alg/../core/img.h:
src/ui/../alg/../core/err.h:
src/ui/../alg/filt.h:
src/ui/../alg/hist.h:
src/ui/../alg/histeq.h:
src/ui/../alg/iwin.h:
src/ui/../alg/oslice.h:
src/ui/../alg/../core/vol.h:
src/ui/../alg/../core/mat.h:
src/ui/../alg/pctl.h:
src/ui/../alg/probe.h:
src/ui/../alg/roi.h:
src/ui/../alg/bspline.h:
src/ui/../alg/rot.h:
src/ui/../alg/zoom.h:
src/ui/../core/orient.h:
src/ui/../core/mat.h:
src/ui/../io/vio.h:
src/ui/../io/../core/err.h:
src/ui/../io/../core/img.h:
src/ui/../io/../core/vol.h:
src/ui/../io/raw.h:
src/ui/../out/out_png.h:
src/ui/../out/../core/err.h:
src/ui/../out/../core/pix.h:
src/ui/../out/../core/err.h:
src/ui/../out/../core/img.h:
src/ui/../out/plot.h:
src/ui/ui_int.h:
src/ui/../job/sched.h:
src/ui/../job/../core/err.h:
src/ui/../job/job.h:
src/ui/../job/../core/progress.h:
src/ui/../script/key.h:
src/ui/../script/../core/err.h:
src/ui/../script/menu.h:
src/ui/../script/key.h:
src/ui/../script/optable.h:
src/ui/../script/menu.h:
src/ui/ui.h:
src/ui/../core/img.h:
src/ui/../core/pix.h:
src/ui/../core/vol.h:
src/ui/../out/term.h:
