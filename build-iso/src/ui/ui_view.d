build-iso/src/ui/ui_view.o: src/ui/ui_view.c src/ui/../alg/oslice.h \
 src/ui/../alg/../core/err.h src/ui/../alg/../core/img.h \
 src/ui/../alg/../core/err.h src/ui/../alg/../core/vol.h \
 src/ui/../alg/../core/mat.h src/ui/../alg/zoom.h src/ui/../core/draw.h \
 src/ui/../core/pix.h src/ui/../core/err.h src/ui/../core/img.h \
 src/ui/../out/plot.h src/ui/../out/../core/err.h \
 src/ui/../out/../core/pix.h src/ui/ui_int.h src/ui/../job/sched.h \
 src/ui/../job/../core/err.h src/ui/../job/job.h \
 src/ui/../job/../core/progress.h src/ui/../script/key.h \
 src/ui/../script/../core/err.h src/ui/../script/menu.h \
 src/ui/../script/key.h src/ui/../script/optable.h \
 src/ui/../script/menu.h src/ui/ui.h src/ui/../core/img.h \
 src/ui/../core/pix.h src/ui/../core/vol.h src/ui/../out/term.h
src/ui/../alg/oslice.h:
src/ui/../alg/../core/err.h:
src/ui/../alg/../core/img.h:
src/ui/../alg/../core/err.h:
src/ui/../alg/../core/vol.h:
src/ui/../alg/../core/mat.h:
src/ui/../alg/zoom.h:
src/ui/../core/draw.h:
src/ui/../core/pix.h:
src/ui/../core/err.h:
src/ui/../core/img.h:
src/ui/../out/plot.h:
src/ui/../out/../core/err.h:
src/ui/../out/../core/pix.h:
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
