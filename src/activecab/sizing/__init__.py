"""Hardware sizing: flow and power, accumulator, valve and sensors (thesis 5.5.3, 7, 8)."""
