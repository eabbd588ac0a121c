/* QEMU's MPS2 boards (mps2-an385: Cortex-M3, mps2-an386: Cortex-M4F) share this memory map:
   4 MiB of code SRAM at 0x0 (the vector table lives there) and 4 MiB of data SRAM. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
