// mock_jatos.js — a stand-in for the jatos.js a JATOS server serves beside a study's page,
// for the test of `mien-evolver study export --jatos` (evaluation_jspsych.test.mjs). It
// keeps to the part of JATOS's documented jatos.js API the page uses: jatos.onLoad(callback),
// jatos.workerId, jatos.urlQueryParameters, jatos.submitResultData(data) returning a Promise, jatos.endStudy().
// What the page sent is kept in window.mockJatos for the test to read.
(() => {
  const state = { loaded: false, submitted: [], ended: false };
  window.mockJatos = state;
  window.jatos = {
    workerId: 4711,
    urlQueryParameters: {},
    onLoad(callback) {
      setTimeout(() => { state.loaded = true; callback(); }, 50);  // asynchronously, as JATOS does
    },
    submitResultData(data) {
      if (!state.loaded) return Promise.reject(new Error('submitResultData before onLoad'));
      state.submitted.push(String(data));
      return new Promise((resolve) => setTimeout(resolve, 20));
    },
    endStudy() {
      if (!state.submitted.length) throw new Error('endStudy before any result data');
      state.ended = true;
    },
  };
})();
