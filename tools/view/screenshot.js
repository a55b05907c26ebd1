// Opens URL in headless Chromium (Debian's), waits SECONDS (with `play`: waits 15 s for the
// recording to load, then starts playback and waits SECONDS), saves a 1600x1000 screenshot.
// Page errors are printed and make the exit code 1.
//
//   node screenshot.js URL OUT.png SECONDS [play]
'use strict';
const {chromium} = require('playwright-core');

(async () => {
  const [url, png, seconds, play] = process.argv.slice(2);
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    // software WebGL for the 3D panel on a machine without a GPU
    args: ['--no-sandbox', '--use-gl=swiftshader', '--enable-unsafe-swiftshader'],
  });
  const page = await browser.newPage({viewport: {width: 1600, height: 1000}});
  let errors = 0;
  page.on('pageerror', (e) => {
    errors++;
    console.log('page error:', String(e).slice(0, 300));
  });
  await page.goto(url);
  if (play) {
    await page.waitForTimeout(15000);
    await page.keyboard.press('Space');
  }
  await page.waitForTimeout(parseFloat(seconds) * 1000);
  await page.screenshot({path: png});
  console.log(`${png}: ${await page.title()}`);
  await browser.close();
  process.exit(errors ? 1 : 0);
})();
