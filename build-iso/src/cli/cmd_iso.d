build-iso/src/cli/cmd_iso.o: src/cli/cmd_iso.c src/cli/../alg/iso.h \
 src/cli/../alg/../core/err.h src/cli/../alg/../core/mesh.h \
 src/cli/../alg/../core/err.h src/cli/../alg/../core/progress.h \
 src/cli/../alg/../core/vol.h src/cli/../alg/../core/mat.h \
 src/cli/../alg/meshm.h src/cli/../alg/rast.h \
 src/cli/../alg/../core/img.h src/cli/../alg/shade.h \
 src/cli/../alg/view.h src/cli/../core/alloc.h src/cli/../core/err.h \
 src/cli/../io/meshio.h src/cli/../io/../core/err.h \
 src/cli/../io/../core/mesh.h src/cli/cli.h src/cli/../core/err.h \
 src/cli/../core/img.h src/cli/../core/vol.h src/cli/../io/vio.h \
 src/cli/../io/../core/img.h src/cli/../io/../core/vol.h \
 src/cli/../io/raw.h
src/cli/../alg/iso.h:
src/cli/../alg/../core/err.h:
src/cli/../alg/../core/mesh.h:
src/cli/../alg/../core/err.h:
src/cli/../alg/../core/progress.h:
src/cli/../alg/../core/vol.h:
src/cli/../alg/../core/mat.h:
src/cli/../alg/meshm.h:
src/cli/../alg/rast.h:
src/cli/../alg/../core/img.h:
src/cli/../alg/shade.h:
src/cli/../alg/view.h:
src/cli/../core/alloc.h:
src/cli/../core/err.h:
src/cli/../io/meshio.h:
src/cli/../io/../core/err.h:
src/cli/../io/../core/mesh.h:
src/cli/cli.h:
src/cli/../core/err.h:
src/cli/../core/img.h:
src/cli/../core/vol.h:
src/cli/../io/vio.h:
src/cli/../io/../core/img.h:
src/cli/../io/../core/vol.h:
src/cli/../io/raw.h:
