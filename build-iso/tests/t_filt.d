build-iso/tests/t_filt.o: tests/t_filt.c src/alg/filt.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h \
 src/io/vio.h src/io/../core/err.h src/io/../core/img.h \
 src/io/../core/vol.h src/io/../core/err.h src/io/../core/mat.h \
 src/io/raw.h tests/t.h
src/alg/filt.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:
src/io/vio.h:
src/io/../core/err.h:
src/io/../core/img.h:
src/io/../core/vol.h:
src/io/../core/err.h:
src/io/../core/mat.h:
src/io/raw.h:
tests/t.h:
