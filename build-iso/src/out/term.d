build-iso/src/out/term.o: src/out/term.c src/out/term.h
src/out/term.h:
