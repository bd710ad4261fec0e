build-iso/src/job/job.o: src/job/job.c src/job/job.h \
 src/job/../core/err.h src/job/../core/progress.h src/job/job_impl.h
src/job/job.h:
src/job/../core/err.h:
src/job/../core/progress.h:
src/job/job_impl.h:
