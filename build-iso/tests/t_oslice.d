build-iso/tests/t_oslice.o: tests/t_oslice.c src/alg/oslice.h \
 src/alg/../core/err.h src/alg/../core/img.h src/alg/../core/err.h \
 src/alg/../core/vol.h src/alg/../core/mat.h src/alg/pctl.h \
 src/alg/phantom.h src/alg/zoom.h src/core/orient.h src/core/mat.h \
 src/io/vio.h src/io/../core/err.h src/io/../core/img.h \
 src/io/../core/vol.h src/io/raw.h tests/t.h
src/alg/oslice.h:
src/alg/../core/err.h:
src/alg/../core/img.h:
src/alg/../core/err.h:
src/alg/../core/vol.h:
src/alg/../core/mat.h:
src/alg/pctl.h:
src/alg/phantom.h:
src/alg/zoom.h:
src/core/orient.h:
src/core/mat.h:
src/io/vio.h:
src/io/../core/err.h:
src/io/../core/img.h:
src/io/../core/vol.h:
src/io/raw.h:
tests/t.h:
