#pragma once
// The rollout hot path (forward kinematics, collision pairs, rollout stages) is compiled twice:
// for the build's -march (AVX2, 8 floats a register, 2 per 16-lane array) and for x86-64-v4
// (AVX-512, one register per array). The loader picks the clone the CPU runs (GCC function
// multiversioning through an ifunc), so one binary uses AVX-512 where a robot PC has it.
// Off in sanitizer and clang builds, which check correctness, not speed.
#if defined(COSMIK_MULTIVERSION_KERNELS)
#define COSMIK_KERNEL_TARGETS __attribute__((target_clones("arch=x86-64-v4", "default")))
#else
#define COSMIK_KERNEL_TARGETS
#endif
