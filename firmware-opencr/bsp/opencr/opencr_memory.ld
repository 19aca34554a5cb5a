/* Budgets of the OpenCR images (issue: flash <= 64 KiB, RAM <= 32 KiB with the stack); the
   link fails above them. RAM is SRAM1/SRAM2 (0x20010000, 256 KiB): executable, so functions
   that must run while the flash is busy live there, and uncached (the data cache stays off). */
_flash_budget = 64K;
_ram_budget = 32K;
_stack_size = 8K;
