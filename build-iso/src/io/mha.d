build-iso/src/io/mha.o: src/io/mha.c src/io/mha.h src/io/../core/err.h \
 src/io/../core/vol.h src/io/../core/err.h src/io/../core/mat.h \
 src/io/../core/alloc.h src/io/../core/bswap.h src/io/afile.h \
 src/io/rfile.h
src/io/mha.h:
src/io/../core/err.h:
src/io/../core/vol.h:
src/io/../core/err.h:
src/io/../core/mat.h:
src/io/../core/alloc.h:
src/io/../core/bswap.h:
src/io/afile.h:
src/io/rfile.h:
