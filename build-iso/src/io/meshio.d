build-iso/src/io/meshio.o: src/io/meshio.c src/io/meshio.h \
 src/io/../core/err.h src/io/../core/mesh.h src/io/../core/err.h \
 src/io/../core/bswap.h src/io/afile.h
src/io/meshio.h:
src/io/../core/err.h:
src/io/../core/mesh.h:
src/io/../core/err.h:
src/io/../core/bswap.h:
src/io/afile.h:
