build-iso/src/io/raw.o: src/io/raw.c src/io/raw.h src/io/../core/err.h \
 src/io/../core/vol.h src/io/../core/err.h src/io/../core/mat.h \
 src/io/../core/alloc.h src/io/../core/bswap.h src/io/afile.h \
 src/io/rfile.h
src/io/raw.h:
src/io/../core/err.h:
src/io/../core/vol.h:
src/io/../core/err.h:
src/io/../core/mat.h:
src/io/../core/alloc.h:
src/io/../core/bswap.h:
src/io/afile.h:
src/io/rfile.h:
