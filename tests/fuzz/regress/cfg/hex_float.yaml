duration_s: 0x1p-10
