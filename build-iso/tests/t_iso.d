build-iso/tests/t_iso.o: tests/t_iso.c src/alg/iso.h \
 src/alg/../core/err.h src/alg/../core/mesh.h src/alg/../core/err.h \
 src/alg/../core/progress.h src/alg/../core/vol.h src/alg/../core/mat.h \
 src/alg/iso_tables.h src/alg/meshm.h src/alg/phantom.h src/core/alloc.h \
 src/core/err.h src/core/mat.h src/io/vio.h src/io/../core/err.h \
 src/io/../core/img.h src/io/../core/err.h src/io/../core/vol.h \
 src/io/raw.h tests/t.h
src/alg/iso.h:
src/alg/../core/err.h:
src/alg/../core/mesh.h:
src/alg/../core/err.h:
src/alg/../core/progress.h:
src/alg/../core/vol.h:
src/alg/../core/mat.h:
src/alg/iso_tables.h:
src/alg/meshm.h:
src/alg/phantom.h:
src/core/alloc.h:
src/core/err.h:
src/core/mat.h:
src/io/vio.h:
src/io/../core/err.h:
src/io/../core/img.h:
src/io/../core/err.h:
src/io/../core/vol.h:
src/io/raw.h:
tests/t.h:
