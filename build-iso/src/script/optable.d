build-iso/src/script/optable.o: src/script/optable.c src/script/optable.h \
 src/script/menu.h src/script/../core/err.h src/script/key.h
src/script/optable.h:
src/script/menu.h:
src/script/../core/err.h:
src/script/key.h:
