build-iso/tests/t_rast.o: tests/t_rast.c src/alg/rast.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h \
 src/alg/../core/mesh.h src/alg/../core/progress.h src/alg/shade.h \
 src/alg/view.h src/core/alloc.h src/core/err.h src/core/pix.h \
 src/core/img.h src/out/out_png.h src/out/../core/err.h \
 src/out/../core/pix.h tests/t.h
src/alg/rast.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:
src/alg/../core/mesh.h:
src/alg/../core/progress.h:
src/alg/shade.h:
src/alg/view.h:
src/core/alloc.h:
src/core/err.h:
src/core/pix.h:
src/core/img.h:
src/out/out_png.h:
src/out/../core/err.h:
src/out/../core/pix.h:
tests/t.h:
