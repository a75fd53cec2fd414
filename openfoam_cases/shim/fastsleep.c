/*
 * Poll shim for OpenFOAM's lumpedPointMotion coupler, loaded with LD_PRELOAD.
 *
 * While waiting for the external side, the coupler checks its lock file and then
 * calls sleep(waitInterval) with a whole number of seconds (at least 1). One beam
 * iteration takes milliseconds, so every exchange would cost a second. This file
 * replaces sleep() in the pimpleFoam process: sleep(n) waits n milliseconds instead.
 * Nothing else in pimpleFoam's solve path calls sleep().
 */
#include <unistd.h>

unsigned int sleep(unsigned int seconds)
{
    usleep((useconds_t)seconds * 1000u);
    return 0;
}
