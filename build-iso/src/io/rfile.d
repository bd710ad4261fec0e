build-iso/src/io/rfile.o: src/io/rfile.c src/io/rfile.h \
 src/io/../core/err.h src/io/../core/alloc.h src/io/../core/err.h
src/io/rfile.h:
src/io/../core/err.h:
src/io/../core/alloc.h:
src/io/../core/err.h:
