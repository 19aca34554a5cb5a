/* OpenCR 1.0 image behind the stock ROBOTIS bootloader, which keeps flash sectors 0-4 and
   jumps to 0x08040000 (sectors 5-7, 768 KiB). Parameters live in sector 3 (0x08018000). */
INCLUDE opencr_memory.ld
MEMORY
{
  FLASH (rx) : ORIGIN = 0x08040000, LENGTH = 768K
  RAM  (rwx) : ORIGIN = 0x20010000, LENGTH = 256K
}
INCLUDE opencr_sections.ld
