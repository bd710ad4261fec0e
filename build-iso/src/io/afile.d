build-iso/src/io/afile.o: src/io/afile.c src/io/afile.h \
 src/io/../core/err.h
src/io/afile.h:
src/io/../core/err.h:
