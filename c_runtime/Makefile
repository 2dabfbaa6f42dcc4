# c_runtime/Makefile -- builds generated sources + this runtime into libhexgen.a and libhexgen.so.
#
#   make -C c_runtime GEN=path/to/generated OUT=path/to/build [CC=gcc] [CFLAGS_EXTRA=...] [PIC=]
#
# GEN is a folder written by `hexgen generate` (it provides sources.mk); OUT receives the objects
# and libraries. The flags are the project's warning policy: C99, -Wall -Wextra -Werror -pedantic.

GEN ?= ../generated
OUT ?= build
CC ?= cc
AR ?= ar
OPT ?= -O2
CFLAGS_WARN := -std=c99 -Wall -Wextra -Werror -pedantic
CFLAGS_EXTRA ?=
PIC ?= -fPIC
LDFLAGS_EXTRA ?=
RUNTIME_DIR := $(dir $(lastword $(MAKEFILE_LIST)))

include $(GEN)/sources.mk

RUNTIME_SOURCES := hx_runtime.c hx_qp.c hx_qp_warm.c
SOURCES := $(addprefix $(GEN)/,$(HX_GENERATED_SOURCES)) $(addprefix $(RUNTIME_DIR),$(RUNTIME_SOURCES))
OBJECTS := $(addprefix $(OUT)/,$(notdir $(SOURCES:.c=.o)))
CFLAGS_ALL := $(CFLAGS_WARN) $(OPT) $(PIC) -I$(GEN) -I$(RUNTIME_DIR) $(CFLAGS_EXTRA)

all: $(OUT)/libhexgen.a $(OUT)/libhexgen.so

# Cross builds (firmware): the static library only, e.g.
#   make -C c_runtime static GEN=... OUT=... CC=arm-none-eabi-gcc PIC= CFLAGS_EXTRA="-mcpu=cortex-m4 ..."
static: $(OUT)/libhexgen.a

$(OUT):
	mkdir -p $(OUT)

$(OUT)/%.o: $(GEN)/%.c $(addprefix $(GEN)/,$(HX_GENERATED_HEADERS)) | $(OUT)
	$(CC) $(CFLAGS_ALL) -c $< -o $@

$(OUT)/%.o: $(RUNTIME_DIR)%.c $(wildcard $(RUNTIME_DIR)*.h) $(GEN)/hexgen.h | $(OUT)
	$(CC) $(CFLAGS_ALL) -c $< -o $@

$(OUT)/libhexgen.a: $(OBJECTS)
	$(AR) rcs $@ $^

$(OUT)/libhexgen.so: $(OBJECTS)
	$(CC) -shared -o $@ $^ -lm $(LDFLAGS_EXTRA)

clean:
	rm -f $(OBJECTS) $(OUT)/libhexgen.a $(OUT)/libhexgen.so

.PHONY: all static clean
