build-iso/src/io/npy.o: src/io/npy.c src/io/npy.h src/io/../core/err.h \
 src/io/../core/vol.h src/io/../core/err.h src/io/../core/mat.h \
 src/io/../core/alloc.h src/io/../core/bswap.h src/io/rfile.h
src/io/npy.h:
src/io/../core/err.h:
src/io/../core/vol.h:
src/io/../core/err.h:
src/io/../core/mat.h:
src/io/../core/alloc.h:
src/io/../core/bswap.h:
src/io/rfile.h:
