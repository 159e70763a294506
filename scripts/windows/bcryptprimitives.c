/* A stand-in for Windows' bcryptprimitives.dll, for running the Windows
 * build under Debian's Wine 8, which lacks it. Rust's standard library
 * imports ProcessPrng from it (for HashMap seeds and the like); this
 * forwards to advapi32's RtlGenRandom (SystemFunction036), which Wine has.
 * Only for tests under Wine: real Windows (10 and later) has the DLL. */
#include <windows.h>

BOOLEAN NTAPI SystemFunction036(PVOID buffer, ULONG length);

BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length)
{
    while (length > 0) {
        ULONG chunk = length > 0x40000000 ? 0x40000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk))
            return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
