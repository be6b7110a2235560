# Nano firmware: avr-gcc + avr-libc only (no Arduino IDE, no arduino-mk).
#   make                      build into $(BUILD) (default ./build), print flash/RAM use
#   make BUILD=/some/dir      build elsewhere (catkin does this)
#   make flash PORT=/dev/ttyUSB0 [UPLOAD_BAUD=57600]   upload with avrdude (old Nano bootloader: 57600)
MCU ?= atmega328p
F_CPU ?= 16000000UL
BUILD ?= build
PORT ?= /dev/ttyUSB0
UPLOAD_BAUD ?= 115200

CC := avr-gcc
OBJCOPY := avr-objcopy
SIZE := avr-size
CFLAGS := -mmcu=$(MCU) -DF_CPU=$(F_CPU) -Os -std=gnu99 -Wall -Wextra -Werror -I../include \
          -ffunction-sections -fdata-sections
LDFLAGS := -mmcu=$(MCU) -Wl,--gc-sections
SOURCES := loadcell.c
HEADERS := ../include/quadruped_loadcell/lc_frame.h

all: $(BUILD)/loadcell.hex

$(BUILD)/loadcell.elf: $(SOURCES) $(HEADERS) Makefile
	mkdir -p $(BUILD)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $(SOURCES)
	$(SIZE) $@

$(BUILD)/loadcell.hex: $(BUILD)/loadcell.elf
	$(OBJCOPY) -O ihex -R .eeprom $< $@

flash: $(BUILD)/loadcell.hex
	avrdude -p m328p -c arduino -P $(PORT) -b $(UPLOAD_BAUD) -U flash:w:$<:i

clean:
	rm -rf $(BUILD)

.PHONY: all flash clean
