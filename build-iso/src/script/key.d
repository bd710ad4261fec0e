build-iso/src/script/key.o: src/script/key.c src/script/key.h \
 src/script/../core/err.h
src/script/key.h:
src/script/../core/err.h:
