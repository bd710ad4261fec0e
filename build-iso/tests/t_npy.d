build-iso/tests/t_npy.o: tests/t_npy.c src/core/bswap.h src/core/err.h \
 src/core/vol.h src/core/err.h src/core/mat.h src/io/npy.h \
 src/io/../core/err.h src/io/../core/vol.h tests/t.h
src/core/bswap.h:
src/core/err.h:
src/core/vol.h:
src/core/err.h:
src/core/mat.h:
src/io/npy.h:
src/io/../core/err.h:
src/io/../core/vol.h:
tests/t.h:
