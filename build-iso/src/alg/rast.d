build-iso/src/alg/rast.o: src/alg/rast.c src/alg/rast.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h \
 src/alg/../core/mesh.h src/alg/../core/progress.h src/alg/shade.h \
 src/alg/view.h src/alg/../core/alloc.h src/alg/../core/orient.h \
 src/alg/../core/mat.h
src/alg/rast.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:
src/alg/../core/mesh.h:
src/alg/../core/progress.h:
src/alg/shade.h:
src/alg/view.h:
src/alg/../core/alloc.h:
src/alg/../core/orient.h:
src/alg/../core/mat.h:
