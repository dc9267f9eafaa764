"""On-board perception beyond raw readings: tracking moving obstacles from the ranging ring."""
