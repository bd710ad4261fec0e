build-iso/src/alg/iso.o: src/alg/iso.c src/alg/iso.h \
 src/alg/../core/err.h src/alg/../core/mesh.h src/alg/../core/err.h \
 src/alg/../core/progress.h src/alg/../core/vol.h src/alg/../core/mat.h \
 src/alg/../core/alloc.h src/alg/../core/mat.h src/alg/iso_tables.h
src/alg/iso.h:
src/alg/../core/err.h:
src/alg/../core/mesh.h:
src/alg/../core/err.h:
src/alg/../core/progress.h:
src/alg/../core/vol.h:
src/alg/../core/mat.h:
src/alg/../core/alloc.h:
src/alg/../core/mat.h:
src/alg/iso_tables.h:
