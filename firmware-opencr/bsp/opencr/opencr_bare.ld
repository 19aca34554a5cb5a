/* OpenCR 1.0 image replacing the ROBOTIS bootloader, at the start of flash. It must stay in
   sectors 0-2 (96 KiB): sector 3 (0x08018000) holds the parameters. */
INCLUDE opencr_memory.ld
MEMORY
{
  FLASH (rx) : ORIGIN = 0x08000000, LENGTH = 96K
  RAM  (rwx) : ORIGIN = 0x20010000, LENGTH = 256K
}
INCLUDE opencr_sections.ld
