build-iso/src/io/dcm.o: src/io/dcm.c src/io/dcm.h src/io/../core/err.h \
 src/io/../core/vol.h src/io/../core/err.h src/io/../core/mat.h \
 src/io/../core/alloc.h src/io/../core/bswap.h src/io/dcmparse.h \
 src/io/rfile.h
src/io/dcm.h:
src/io/../core/err.h:
src/io/../core/vol.h:
src/io/../core/err.h:
src/io/../core/mat.h:
src/io/../core/alloc.h:
src/io/../core/bswap.h:
src/io/dcmparse.h:
src/io/rfile.h:
