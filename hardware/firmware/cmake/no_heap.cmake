# What the firmware must never link: the heap (malloc and friends, sbrk, every operator new and delete)
# and the printf family (which pulls in the heap and ~20 kB of formatting). Two independent checks:
#  1. at link time, -Wl,--wrap=SYMBOL for each name below with no __wrap_SYMBOL anywhere: any reference
#     becomes an undefined reference to __wrap_SYMBOL and the link fails, naming the caller;
#  2. after the link (post_link.cmake), arm-none-eabi-nm over the ELF: no symbol, defined or not,
#     may match SMC_NO_HEAP_PATTERNS (catches what --wrap cannot: a definition in the same object
#     file as its use, e.g. a home-made malloc, or a variant missing from the list).
# Read by hardware/firmware/CMakeLists.txt (the --wrap options) and post_link.cmake (the patterns).
set(SMC_NO_HEAP_SYMBOLS
  # heap
  malloc calloc realloc free memalign aligned_alloc posix_memalign valloc pvalloc
  _malloc_r _calloc_r _realloc_r _free_r _memalign_r _sbrk _sbrk_r sbrk
  # operator new / delete (size_t is unsigned int, "j", on arm-none-eabi)
  _Znwj _Znaj _ZnwjRKSt9nothrow_t _ZnajRKSt9nothrow_t _ZnwjSt11align_val_t _ZnajSt11align_val_t
  _ZnwjSt11align_val_tRKSt9nothrow_t _ZnajSt11align_val_tRKSt9nothrow_t
  _ZdlPv _ZdaPv _ZdlPvj _ZdaPvj _ZdlPvRKSt9nothrow_t _ZdaPvRKSt9nothrow_t _ZdlPvSt11align_val_t
  _ZdaPvSt11align_val_t _ZdlPvjSt11align_val_t _ZdaPvjSt11align_val_t
  # the printf family and stdio output
  printf sprintf snprintf vprintf vsprintf vsnprintf fprintf vfprintf dprintf vdprintf asprintf vasprintf
  iprintf siprintf sniprintf fiprintf viprintf vsiprintf vsniprintf vfiprintf
  _printf_r _sprintf_r _snprintf_r _vfprintf_r _svfprintf_r _vfiprintf_r _svfiprintf_r _vsnprintf_r
  puts fputs putchar fputc putc _puts_r _fputs_r _putchar_r _fputc_r _putc_r
)
# Regular expressions on symbol names (anchored where a bare word would match too much).
set(SMC_NO_HEAP_PATTERNS
  "malloc" "^_?_?(calloc|realloc|free|memalign|aligned_alloc|posix_memalign|valloc|pvalloc)(_r)?$"
  "sbrk" "^_Zn[wa]" "^_Zd[la]" "printf" "^_?(f?puts|putchar|f?putc)(_r)?$"
)
