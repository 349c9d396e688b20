name: [unclosed
body: {mass_kg: 1
